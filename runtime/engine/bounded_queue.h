#pragma once
// A bounded lock-free many-producer queue for one stream's inputs (phoneme events, live
// controls): moodycamel::ConcurrentQueue underneath, so several sources may feed one stream
// and each producer's items stay in order.
//
// Threads: try_push from any thread; try_pop from the stream's engine worker only.
// Bound: at most `capacity` items are queued; a push beyond it is dropped and counted (the
// count is exact: an atomic size reservation precedes each enqueue). Storage for `capacity`
// items is preallocated; try_pop never allocates, locks or blocks.
//
// The definitions are in bounded_queue_impl.h, instantiated once per item type by the file
// that owns that type's queue (phoneme_queue.cpp, control_queue.cpp), which keeps
// concurrentqueue.h out of the headers.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace jali::engine {

template <typename T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity);  // control thread; capacity > 0
  ~BoundedQueue();
  BoundedQueue(const BoundedQueue&) = delete;
  BoundedQueue& operator=(const BoundedQueue&) = delete;

  // Any thread. False: full, dropped and counted.
  bool try_push(const T& item) noexcept;
  // The stream's worker only. False: empty.
  bool try_pop(T& out) noexcept;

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
