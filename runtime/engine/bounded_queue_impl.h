#pragma once
// BoundedQueue's definitions (bounded_queue.h). Include only where a queue type is
// instantiated: `template class BoundedQueue<Item>;`.
#include <concurrentqueue.h>

#include <new>
#include <stdexcept>

#include "runtime/engine/bounded_queue.h"

namespace jali::engine {

template <typename T>
struct BoundedQueue<T>::Impl {
  explicit Impl(std::size_t capacity) : q(capacity) {}
  moodycamel::ConcurrentQueue<T> q;
};

template <typename T>
BoundedQueue<T>::BoundedQueue(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("BoundedQueue: capacity must be > 0");
  impl_ = std::make_unique<Impl>(capacity);
}

template <typename T>
BoundedQueue<T>::~BoundedQueue() = default;

template <typename T>
bool BoundedQueue<T>::try_push(const T& item) noexcept {
  // Reserve a slot first, so the bound holds exactly however many producers race.
  if (size_.fetch_add(1, std::memory_order_acq_rel) >= capacity_) {
    size_.fetch_sub(1, std::memory_order_acq_rel);
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  // enqueue (not try_enqueue): the blocks were preallocated for `capacity` items; in the rare
  // case a producer's first use needs its own small index, that producer's (non-real-time)
  // thread may allocate it.
  bool ok = false;
  try {
    ok = impl_->q.enqueue(item);
  } catch (const std::bad_alloc&) {
    ok = false;
  }
  if (!ok) {
    size_.fetch_sub(1, std::memory_order_acq_rel);
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  pushed_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

template <typename T>
bool BoundedQueue<T>::try_pop(T& out) noexcept {
  // The reservation precedes every enqueue, so an empty count means nothing to take: skip the
  // queue's scan of its producers, which is most of the cost of a pop that finds nothing.
  if (size_.load(std::memory_order_acquire) == 0) return false;
  if (!impl_->q.try_dequeue(out)) return false;
  size_.fetch_sub(1, std::memory_order_acq_rel);
  return true;
}

}  // namespace jali::engine
