#pragma once
// A bounded single-producer/single-consumer ring of trivially copyable items: every lock-free
// hand-over between two threads goes through one (audio blocks to a worker or a device, frames
// to a sink or the publisher, decoded OSC input to the engine).
//
// Threads and index ownership: exactly one producer calls the producer functions and exactly one
// consumer the consumer functions. The producer alone writes tail_ (items pushed so far), the
// consumer alone head_ (items released so far); each publishes its index with a release store
// after copying, and reads the other's with an acquire load before copying, so an item's bytes
// are ordered by the index hand-over. Plain std::atomic, so ThreadSanitizer sees every edge
// (moodycamel's queues use stand-alone fences, which GCC's ThreadSanitizer cannot follow).
// The indices are monotonic 64-bit counters masked into a power-of-two array: full and empty
// are never ambiguous, and they never wrap in practice (2^64 samples at 48 kHz is 12 million
// years).
//
// The capacity is exact, as asked; the storage is the next power of two, allocated and zeroed at
// construction (every page touched then, not on a real-time thread later). Afterwards nothing
// here allocates, locks or blocks: a full ring refuses the push and the caller drops and counts.
// Waking a sleeping consumer is the caller's business (rt::Wakeup, ReadyStreams).
#include <algorithm>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <type_traits>

namespace jali::rt {

template <class T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "items are copied into preallocated slots");

 public:
  // Control thread. Throws std::invalid_argument for a capacity of 0 or beyond 2^40 items.
  explicit SpscRing(std::size_t capacity) : capacity_(capacity) {
    if (capacity == 0 || capacity > (std::size_t{1} << 40))
      throw std::invalid_argument("SpscRing: capacity must be 1..2^40 items");
    slots_ = std::make_unique<T[]>(std::bit_ceil(capacity));
    mask_ = std::bit_ceil(capacity) - 1;
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const noexcept { return capacity_; }

  // Producer. False when full.
  bool try_push(const T& item) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= capacity_) return false;
    slots_[tail & mask_] = item;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  // Producer: all of `items`, or none (false) when they do not fit whole.
  bool try_push(std::span<const T> items) noexcept {
    const std::size_t n = items.size();
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (n > capacity_ - (tail - head_.load(std::memory_order_acquire))) return false;
    copy_in(tail, items.data(), n);
    tail_.store(tail + n, std::memory_order_release);
    return true;
  }
  // Producer: room for at least this many more items (the consumer may free more meanwhile).
  std::size_t free_space() const noexcept {
    return capacity_ - static_cast<std::size_t>(tail_.load(std::memory_order_relaxed) -
                                                head_.load(std::memory_order_acquire));
  }

  // Consumer. False when empty.
  bool try_pop(T& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    out = slots_[head & mask_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  // Consumer: copies up to out.size() of the oldest items into `out` and releases them; returns
  // how many.
  std::size_t pop(std::span<T> out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    const auto n = static_cast<std::size_t>(
        std::min<std::uint64_t>(out.size(), tail_.load(std::memory_order_acquire) - head));
    copy_out(head, out.data(), n);
    head_.store(head + n, std::memory_order_release);
    return n;
  }
  // Consumer: the oldest item, left in the ring (nullptr when empty); valid until it is popped.
  const T* front() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[head & mask_];
  }

  // Any thread: items pushed so far and items released so far (monotonic); their difference is
  // what the ring holds.
  std::uint64_t pushed() const noexcept { return tail_.load(std::memory_order_acquire); }
  std::uint64_t popped() const noexcept { return head_.load(std::memory_order_acquire); }

 private:
  // Ring positions [at, at + n) as at most two contiguous runs of the storage.
  void copy_in(std::uint64_t at, const T* from, std::size_t n) noexcept {
    if (n == 0) return;
    const std::size_t i = static_cast<std::size_t>(at & mask_);
    const std::size_t first = std::min(n, mask_ + 1 - i);
    std::memcpy(&slots_[i], from, first * sizeof(T));
    if (first < n) std::memcpy(&slots_[0], from + first, (n - first) * sizeof(T));
  }
  void copy_out(std::uint64_t at, T* to, std::size_t n) const noexcept {
    if (n == 0) return;
    const std::size_t i = static_cast<std::size_t>(at & mask_);
    const std::size_t first = std::min(n, mask_ + 1 - i);
    std::memcpy(to, &slots_[i], first * sizeof(T));
    if (first < n) std::memcpy(to + first, &slots_[0], (n - first) * sizeof(T));
  }

  // Constant after construction.
  std::unique_ptr<T[]> slots_;
  std::size_t mask_ = 0;
  std::size_t capacity_;
  // Producer-owned, then consumer-owned, each on its own cache line.
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> head_{0};
};

}  // namespace jali::rt
