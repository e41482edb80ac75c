#pragma once
// UdpBenchSink: the network end of the bench's pipeline, as a FrameSink. On the sink thread it
// encodes each frame (net::FrameEncoder, the chosen profile) and sends the datagrams of the
// frames it was handed together (net::DatagramBatch: non-blocking sendmmsg), like
// net::Publisher's thread does, and records per frame
//   engine latency   emit_ns - audio_arrival_ns          (worker: arrival to frame produced)
//   send latency     after the system call that sent its last datagram returned - audio_arrival_ns
// Both already exclude the look-ahead (audio_arrival_ns is when audio up to t + L arrived).
// The bundle's time tag carries audio_arrival_ns so the LoopbackReceiver can measure arrival.
//
// Threads: write()/close() on the engine's sink thread; accessors on the control thread after
// the engine stopped. Constructor throws jali::InputError (bad profile, socket failure).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "net/datagram_batch.h"
#include "net/frame_encoder.h"
#include "net/udp_socket.h"
#include "runtime/rt/latency_histogram.h"
#include "runtime/sinks/frame_sink.h"

namespace jali::bench {

class UdpBenchSink final : public sinks::FrameSink, private net::DatagramSink {
 public:
  UdpBenchSink(const net::Endpoint& to, const std::string& profile, double fps, double latency_ms);

  void write(std::span<const Frame> frames) override;
  void close() override {}

  const rt::FineHistogram& engine_latency() const noexcept { return *engine_; }
  const rt::FineHistogram& send_latency() const noexcept { return *send_; }
  std::uint64_t frames() const noexcept { return frames_; }
  std::uint64_t datagrams_sent() const noexcept { return counts_.sent; }
  std::uint64_t datagrams_dropped() const noexcept { return counts_.would_block + counts_.errors; }
  std::uint64_t encode_errors() const noexcept { return encode_errors_; }

 private:
  void on_datagram(std::span<const std::byte> datagram) noexcept override;
  void record_sent() noexcept;

  net::Endpoint to_;
  net::UdpSocket socket_;
  net::DatagramBatch batch_;
  net::FrameEncoder encoder_;
  // Arrival instants of the frames whose datagrams are all in the batch, not yet sent.
  std::vector<std::int64_t> unsent_arrivals_;
  std::unique_ptr<rt::FineHistogram> engine_ = std::make_unique<rt::FineHistogram>();
  std::unique_ptr<rt::FineHistogram> send_ = std::make_unique<rt::FineHistogram>();
  std::uint64_t frames_ = 0;
  net::SendCounts counts_;
  std::uint64_t encode_errors_ = 0;
};

}  // namespace jali::bench
