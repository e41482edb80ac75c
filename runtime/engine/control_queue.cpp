#include "runtime/engine/control_queue.h"

#include <concurrentqueue.h>

#include <new>
#include <stdexcept>

namespace jali::engine {

struct ControlQueue::Impl {
  explicit Impl(std::size_t capacity) : q(capacity) {}
  moodycamel::ConcurrentQueue<StreamControl> q;
};

ControlQueue::ControlQueue(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("ControlQueue: capacity must be > 0");
  impl_ = std::make_unique<Impl>(capacity);
}

ControlQueue::~ControlQueue() = default;

bool ControlQueue::try_push(const StreamControl& control) noexcept {
  // Reserve a slot first, so the bound holds exactly however many senders race.
  if (size_.fetch_add(1, std::memory_order_acq_rel) >= capacity_) {
    size_.fetch_sub(1, std::memory_order_acq_rel);
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  // enqueue (not try_enqueue): blocks for `capacity` controls are preallocated; a sender's first
  // use may allocate its small producer index, on the sender's (non-real-time) thread.
  bool ok = false;
  try {
    ok = impl_->q.enqueue(control);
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

bool ControlQueue::try_pop(StreamControl& out) noexcept {
  if (!impl_->q.try_dequeue(out)) return false;
  size_.fetch_sub(1, std::memory_order_acq_rel);
  return true;
}

}  // namespace jali::engine
