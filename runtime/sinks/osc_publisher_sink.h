#pragma once
// A frame sink that publishes over UDP/OSC through net::Publisher (one bundle per frame, every
// configured destination and profile). The sink thread only queues frames for the publisher's
// own thread, so a slow network never reaches the engine. Time tag: the frame's presentation
// time, Frame::present_ns (the wall time of t_k on its stream's clock); its emit time for a
// frame without one (no audio ever arrived).
#include <span>

#include "net/publisher.h"
#include "runtime/sinks/frame_sink.h"

namespace jali::sinks {

class OscPublisherSink : public FrameSink {
 public:
  // Throws InputError (bad map, socket failure).
  explicit OscPublisherSink(net::PublisherConfig config) : publisher_(std::move(config)) {}

  void write(std::span<const Frame> frames) override {
    for (const Frame& f : frames) publisher_.submit(f, f.present_ns);  // a full queue drops and counts
  }
  void close() override { publisher_.stop(); }

  net::PublisherStats stats() const noexcept { return publisher_.stats(); }

 private:
  net::Publisher publisher_;
};

}  // namespace jali::sinks
