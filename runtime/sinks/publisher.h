#pragma once
// The publisher: a FrameSender (the one OSC send path, frame_sender.h) on a thread of its own,
// for a caller that must not send itself (`jali say` hands it frames from its scheduling loop).
// The engine's OSC sink does not need one: its sink thread sends (osc_publisher_sink.h).
//
//   producer --submit()--> [rt::SpscRing, capacity queue_capacity frames] --> publisher thread
//             never blocks; full queue: the frame is dropped and counted (frames_dropped)
//
// The publisher thread takes what is queued, up to FrameSender::kMaxPending frames, adds it to
// the sender and flushes: frames queued together are sent together, and a batch goes out as
// soon as the queue is empty, so no frame waits for a later one.
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "runtime/sinks/frame_sender.h"

namespace jali::sinks {

struct PublisherConfig : SenderConfig {
  std::size_t queue_capacity = 512;  // frames (> 0); ~8.5 s at 60 fps for one stream
};

class Publisher {
 public:
  // Opens the sockets, builds the encoders (FrameSender), starts the thread.
  // Throws jali::InputError (bad map, socket failure).
  explicit Publisher(PublisherConfig config);
  ~Publisher();  // stop()
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // From ONE producer thread: queues a frame. present_steady_ns as FrameSender::add. Never
  // blocks, never allocates. Returns false when the queue is full (the frame is dropped and
  // counted).
  bool submit(const Frame& frame, std::int64_t present_steady_ns = 0) noexcept;

  // Sends what is queued, then stops the thread. Blocks until it has. Call after the producer
  // has stopped submitting; idempotent.
  void stop() noexcept;

  // Any thread. Counters are read individually (relaxed): a consistent-enough snapshot.
  PublisherStats stats() const noexcept;
  std::size_t destinations() const noexcept;

  // steady_clock ns -> system_clock ns since the Unix epoch, as used for time tags.
  std::int64_t to_unix_ns(std::int64_t steady_ns) const noexcept;

 private:
  struct Impl;
  void run() noexcept;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
};

}  // namespace jali::sinks
