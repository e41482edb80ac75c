#pragma once
// SendTiming: what `jali bench` measures on the send path users ship (OscPublisherSink: the
// engine's sink thread sending through sinks::FrameSender), as the sender's sinks::SendObserver.
// Per frame, on the sink thread:
//   engine latency   emit_ns - audio_arrival_ns   (worker: arrival to frame produced)
//   send latency     sent_ns - audio_arrival_ns   (the system call that sent its last datagram
//                                                  returned)
// Both already exclude the look-ahead (audio_arrival_ns is when audio up to t + L arrived). It
// also keeps each frame's time tag with its audio arrival, so that after the run the loopback
// receiver's datagrams can be matched to their frames (LoopbackReceiver::latency).
//
// Threads: on_sent on the sink thread; the accessors on the control thread once the engine has
// stopped. on_sent never allocates: the tag table is reserved for
// `expected_frames`; frames beyond it are timed but not matched (counted in unmatched()).
#include <cstdint>
#include <memory>
#include <vector>

#include "runtime/sinks/frame_sender.h"
#include "runtime/rt/latency_histogram.h"

namespace jali::bench {

struct SentFrame {
  std::uint64_t tag_ntp = 0;  // the bundles' time tag
  std::int64_t audio_arrival_ns = 0;
};

class SendTiming final : public sinks::SendObserver {
 public:
  explicit SendTiming(std::size_t expected_frames) { sent_.reserve(expected_frames); }

  void on_sent(const Frame& frame, net::TimeTag tag, std::int64_t sent_ns) noexcept override {
    engine_->record(frame.emit_ns - frame.audio_arrival_ns);
    send_->record(sent_ns - frame.audio_arrival_ns);
    if (sent_.size() < sent_.capacity()) sent_.push_back({tag.ntp, frame.audio_arrival_ns});
    else ++unmatched_;
  }

  const rt::FineHistogram& engine_latency() const noexcept { return *engine_; }
  const rt::FineHistogram& send_latency() const noexcept { return *send_; }
  const std::vector<SentFrame>& sent() const noexcept { return sent_; }
  std::uint64_t unmatched() const noexcept { return unmatched_; }

 private:
  std::unique_ptr<rt::FineHistogram> engine_ = std::make_unique<rt::FineHistogram>();
  std::unique_ptr<rt::FineHistogram> send_ = std::make_unique<rt::FineHistogram>();
  std::vector<SentFrame> sent_;
  std::uint64_t unmatched_ = 0;
};

}  // namespace jali::bench
