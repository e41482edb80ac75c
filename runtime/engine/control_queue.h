#pragma once
// The live-control edge of one stream: a bounded lock-free queue of StreamControls
// (moodycamel::ConcurrentQueue: any number of control threads - OSC ingest, a UI, a test - may
// send to one stream; each sender's controls stay in order).
//
// Threads: try_push from any thread; try_pop from the stream's engine worker only.
// Bound: at most `capacity` controls are queued; one more is dropped and counted (exactly: an
// atomic size reservation precedes each enqueue). Storage is preallocated; try_pop never
// allocates, locks or blocks.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "runtime/engine/stream_control.h"

namespace jali::engine {

class ControlQueue {
 public:
  explicit ControlQueue(std::size_t capacity);  // control thread; capacity > 0
  ~ControlQueue();
  ControlQueue(const ControlQueue&) = delete;
  ControlQueue& operator=(const ControlQueue&) = delete;

  // Any thread. False: full, dropped and counted.
  bool try_push(const StreamControl& control) noexcept;
  // The stream's worker only. False: empty.
  bool try_pop(StreamControl& out) noexcept;

  std::size_t capacity() const noexcept { return capacity_; }
  std::uint64_t pushed() const noexcept { return pushed_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t capacity_;
  std::atomic<std::size_t> size_{0};
  std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace jali::engine
