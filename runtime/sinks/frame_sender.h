#pragma once
// FrameSender: the one OSC send path. On the caller's thread it encodes each frame for every
// destination (FrameEncoder: its profile and map) and sends the datagrams of the frames handed
// over together in batches (DatagramBatch: non-blocking sendmmsg, one system call per batch
// instead of one per datagram). The engine's OSC sink runs one on its sink thread, which
// already keeps the network away from the workers (runtime/sinks/osc_publisher_sink.h);
// sinks::Publisher runs one on a thread of its own for callers without one (`jali say`).
//
// Time tags: a frame's presentation time is given as a steady_clock instant (what the engine
// measures with); the sender converts it to the wall clock (system_clock) with an offset
// measured once at construction, so the tags never jump when the wall clock is adjusted
// mid-stream, and writes it as the bundle's NTP time tag.
//
// Threads: add() and flush() from one thread at a time; stats() from any. Buffers are allocated
// at construction; add() and flush() never allocate, lock or block (the sockets do not block:
// a full socket buffer drops the datagram and counts it).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coarticulation/vocabulary/frame.h"
#include "net/datagram_batch.h"
#include "net/destinations.h"
#include "net/frame_encoder.h"
#include "net/time_tag.h"
#include "net/udp_socket.h"

namespace jali::sinks {

// A measurement hook (`jali bench`): told of every frame sent, on the sending thread, once the
// system call that sent the frame's last datagram has returned. It runs on the send path: it
// must be quick and must not block. Without one, the sender pays a null test per batch.
class SendObserver {
 public:
  virtual ~SendObserver() = default;
  // `tag`: the frame's bundles' time tag; `sent_ns`: steady_clock just after that system call.
  virtual void on_sent(const Frame& frame, net::TimeTag tag, std::int64_t sent_ns) noexcept = 0;
};

struct SenderConfig {
  std::vector<net::DestinationConfig> destinations;
  SendObserver* observer = nullptr;  // not owned; outlives the sender
};

struct PublisherStats {
  std::uint64_t frames_submitted = 0;   // handed to the sender (Publisher: accepted by submit())
  std::uint64_t frames_dropped = 0;     // Publisher: submit() found its queue full
  std::uint64_t frames_published = 0;   // frames encoded and sent
  std::uint64_t datagrams_sent = 0;
  std::uint64_t datagrams_dropped = 0;  // the socket buffer was full (send would block)
  std::uint64_t send_errors = 0;        // other send failures (e.g. no route)
  std::uint64_t encode_errors = 0;      // a frame a destination's encoder could not encode
};

class FrameSender {
 public:
  // Frames added between two flushes at most (add() flushes first beyond).
  static constexpr std::size_t kMaxPending = 64;

  // Opens one socket per address family, builds the encoders. Throws jali::InputError (bad map,
  // socket failure).
  explicit FrameSender(SenderConfig config);
  FrameSender(const FrameSender&) = delete;
  FrameSender& operator=(const FrameSender&) = delete;

  // Encodes `frame` for every destination into the batches (a full batch is sent at once).
  // present_steady_ns = steady_clock nanoseconds at which the frame should be shown; 0 = use
  // frame.emit_ns, or the time of sending when that is 0 too.
  void add(const Frame& frame, std::int64_t present_steady_ns) noexcept;
  // Sends what the batches hold: call when nothing more is ready, so no frame waits for later
  // ones.
  void flush() noexcept;

  // Any thread. Counters are read individually (relaxed): a consistent-enough snapshot.
  PublisherStats stats() const noexcept;
  std::size_t destinations() const noexcept { return destinations_.size(); }
  // steady_clock ns -> system_clock ns since the Unix epoch, as used for time tags.
  std::int64_t to_unix_ns(std::int64_t steady_ns) const noexcept { return steady_ns + steady_to_unix_ns_; }

 private:
  struct Destination {
    net::Endpoint endpoint;
    net::FrameEncoder encoder;
    net::DatagramBatch* batch;  // of the socket for its address family
  };
  // The sink the encoders write into: gathers each datagram into its socket's batch.
  struct Gatherer final : net::DatagramSink {
    FrameSender* sender = nullptr;
    Destination* dest = nullptr;
    void on_datagram(std::span<const std::byte> datagram) noexcept override;
  };
  void publish_counts() noexcept;
  void report_sent(std::size_t upto) noexcept;  // tells the observer of pending frames < upto

  net::UdpSocket v4_, v6_;
  net::DatagramBatch v4_batch_{v4_}, v6_batch_{v6_};
  std::vector<Destination> destinations_;
  SendObserver* observer_;
  std::int64_t steady_to_unix_ns_ = 0;
  Gatherer gatherer_;
  net::SendCounts send_counts_;  // the sending thread's; published into the atomics below
  // Frames added since the last flush (kept only for an observer) and how many of them it has
  // been told of.
  struct Pending {
    Frame frame;
    net::TimeTag tag;
  };
  std::array<Pending, kMaxPending> pending_frames_;
  std::size_t pending_ = 0;
  std::size_t reported_ = 0;
  std::atomic<std::uint64_t> frames_added_{0}, frames_sent_{0}, datagrams_sent_{0}, datagrams_dropped_{0},
      send_errors_{0}, encode_errors_{0};
};

}  // namespace jali::sinks
