#pragma once
// SinkRunner: the thread that drives one FrameSink, and the bounded queues that feed it.
//
// Edges: one bounded SPSC frame ring (rt::SpscRing) per engine worker (single producer = that
// worker, single consumer = the sink thread), capacity fixed at construction (rounded up to a
// power of two). The worker calls try_push() (never allocates, locks or blocks; false = full =
// the frame is dropped and counted) and then notify() once per batch (a lock-free semaphore
// post; a system call only when the sink thread sleeps). The sink thread drains every queue,
// hands the frames to FrameSink::write in batches, and sleeps on the semaphore when all are
// empty: no polling.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "runtime/sinks/frame_sink.h"

namespace jali::sinks {

class SinkRunner {
 public:
  // Control thread: allocates `producers` queues of `capacity_frames` each (> 0).
  SinkRunner(FrameSink& sink, int producers, std::size_t capacity_frames);
  ~SinkRunner();  // stop()s
  SinkRunner(const SinkRunner&) = delete;
  SinkRunner& operator=(const SinkRunner&) = delete;

  // Control thread.
  void start();
  // Control thread, after start(): SCHED_FIFO at `priority`; "" or why not (rt::set_fifo_priority).
  std::string set_fifo_priority(int priority);
  // Control thread, after every producer has stopped pushing: drains what is queued, closes the
  // sink, joins the thread. Idempotent.
  void stop() noexcept;

  // Producer `producer` (an engine worker) only. False: the queue is full (or the sink failed):
  // the frame is dropped and counted.
  bool try_push(int producer, const Frame& frame) noexcept;
  // Any producer: wakes the sink thread (call once after a batch of try_push).
  void notify() noexcept;

  // Frame order across producers. The sink thread drains its queues one after another, so two
  // frames of one stream queued by two workers could be written out of order. A worker that
  // takes a stream over from another (work stealing) first checks that the sink thread has
  // taken every frame the other queued for it: queued() after its last push, taken() since.
  // Producer `producer` only: frames it has queued so far.
  std::uint64_t queued(int producer) const noexcept;
  // Any thread: true once the sink thread has taken the first `count` frames of `producer`'s
  // queue (taken frames are written, or dropped and counted, before any frame queued later).
  bool taken(int producer, std::uint64_t count) const noexcept;

  std::uint64_t written_frames() const noexcept { return written_.load(std::memory_order_relaxed); }
  std::uint64_t dropped_frames() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  // The sink's error message, once it failed (read after stop()).
  std::optional<std::string> error() const;

 private:
  struct Queue;
  void run() noexcept;
  bool drain_once() noexcept;  // true if anything was written

  FrameSink& sink_;
  std::vector<std::unique_ptr<Queue>> queues_;
  struct Wake;
  std::unique_ptr<Wake> wake_;
  std::vector<Frame> batch_;  // sink-thread scratch, sized at construction
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::string error_;  // written by the sink thread before failed_ (release)
};

}  // namespace jali::sinks
