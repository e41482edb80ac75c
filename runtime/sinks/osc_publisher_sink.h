#pragma once
// A frame sink that publishes over UDP/OSC (one bundle per frame, every configured destination
// and profile): the one send path, sinks::FrameSender, run on the sink thread. That thread is
// already the engine's hand-over (its queues never block a worker) and the sockets never block,
// so a slow network never reaches the engine. The frames of one write() are sent together, a
// system call per batch of datagrams. Time tag: the frame's presentation time,
// Frame::present_ns (the wall time of t_k on its stream's clock); its emit time for a frame
// without one (no audio ever arrived).
#include <span>

#include "runtime/sinks/frame_sender.h"
#include "runtime/sinks/frame_sink.h"

namespace jali::sinks {

class OscPublisherSink : public FrameSink {
 public:
  // Throws InputError (bad map, socket failure).
  explicit OscPublisherSink(sinks::SenderConfig config) : sender_(std::move(config)) {}

  void write(std::span<const Frame> frames) override {
    for (const Frame& f : frames) sender_.add(f, f.present_ns);  // flushes itself every kMaxPending
    sender_.flush();
  }
  void close() override {}

  sinks::PublisherStats stats() const noexcept { return sender_.stats(); }

 private:
  sinks::FrameSender sender_;
};

}  // namespace jali::sinks
