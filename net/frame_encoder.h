#pragma once
// Turns frames into OSC datagrams for one destination's profile (docs/protocol.md).
// One bundle per frame, its time tag the frame's presentation time. A bundle that would exceed
// max_datagram bytes is split into several bundles with the same time tag, each a complete OSC
// packet in its own datagram; message order is kept, and the profile's "frame complete" message
// (/jali/visemes, /VMC/Ext/Blend/Apply) is always in the last one.
// All buffers are allocated in the constructor; encode() never allocates. One thread at a time.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "coarticulation/vocabulary/frame.h"
#include "net/osc_writer.h"
#include "net/profile.h"
#include "net/retarget_map.h"
#include "net/time_tag.h"

namespace jali::net {

// 1200 bytes of OSC payload keeps a datagram (plus 48 bytes of IPv6 + UDP headers) under
// IPv6's minimum link MTU of 1280 bytes (RFC 8200 §5), so it is never fragmented on any path.
inline constexpr std::size_t kDefaultMaxDatagram = 1200;
inline constexpr std::int32_t kNativeProtocolVersion = 1;

struct EncoderConfig {
  const ProfileSpec* profile = nullptr;  // nullptr = native
  std::optional<RetargetMap> map;        // nullopt = the profile's shipped map
  std::size_t max_datagram = kDefaultMaxDatagram;  // OSC bytes per datagram, 256..65000
  // Put /jali/seq ,i <n> first in every datagram. Always on for native; optional for the others
  // (VMC receivers ignore addresses they do not know, but strict ones may complain).
  bool sequence = false;
  // Native: /jali/announce + /jali/names before every N-th frame, and before a frame whose
  // stated look-ahead (Frame::latency_us) differs from the one last announced.
  std::uint32_t announce_every = 60;
  float fps = 60.0f;                  // announced (native)
  float latency_ms = 0.0f;            // announced (native) while the frames state none
};

class DatagramSink {
 public:
  virtual ~DatagramSink() = default;
  // Called once per finished datagram, in order; the span is valid during the call only.
  virtual void on_datagram(std::span<const std::byte> datagram) noexcept = 0;
};

class FrameEncoder {
 public:
  // Throws jali::InputError for max_datagram outside 256..65000 (every message of every
  // profile fits in 256 bytes: channel names are at most 63 characters) or a bad map.
  explicit FrameEncoder(EncoderConfig config);

  // Encodes one frame; returns the number of datagrams handed to sink, or -1 when the frame
  // could not be encoded (datagrams already handed over for a split frame stay sent).
  int encode(const Frame& frame, TimeTag tag, DatagramSink& sink) noexcept;

  const ProfileSpec& profile() const noexcept { return *profile_; }
  std::uint32_t next_sequence() const noexcept { return seq_; }
  // Channel names (map profiles) in wire order; empty for native.
  std::span<const std::string> channels() const noexcept { return channel_names_; }

 private:
  bool open_bundle(TimeTag tag) noexcept;
  bool flush(DatagramSink& sink) noexcept;
  template <class Write>
  bool put(TimeTag tag, DatagramSink& sink, Write&& write) noexcept;
  bool encode_native(const Frame& frame, TimeTag tag, DatagramSink& sink) noexcept;
  bool encode_announce(float latency_ms, TimeTag tag, DatagramSink& sink) noexcept;
  bool encode_mapped(const Frame& frame, TimeTag tag, DatagramSink& sink) noexcept;

  const ProfileSpec* profile_;
  EncoderConfig config_;
  std::optional<Retargeter> retargeter_;
  std::vector<std::string> channel_names_;
  std::vector<std::string> addresses_;  // Address transport: prefix + channel
  std::vector<std::byte> buffer_;
  OscWriter writer_;
  std::uint32_t seq_ = 0;
  std::uint64_t frames_ = 0;
  std::int32_t announced_latency_us_ = -1;  // the last frame-stated look-ahead announced; -1 none
  int contents_ = 0;    // messages other than /jali/seq in the open bundle
  int datagrams_ = 0;   // sent for the current frame
};

}  // namespace jali::net
