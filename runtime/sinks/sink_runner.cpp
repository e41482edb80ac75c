#include "runtime/sinks/sink_runner.h"

#include <bit>

#include "runtime/rt/wakeup.h"
#include "runtime/rt/thread_name.h"
#include "runtime/rt/thread_priority.h"

#include <algorithm>
#include <exception>
#include <stdexcept>

namespace jali::sinks {

// Bounded SPSC ring of frames. Producer (a worker) owns tail_, consumer (the sink thread) owns
// head_; each reads the other's index with acquire and publishes its own with release, so the
// frame copy is ordered by the index handover. Plain std::atomic so ThreadSanitizer sees the
// synchronisation (moodycamel's ReaderWriterQueue uses standalone fences, which it cannot).
struct SinkRunner::Queue {
  explicit Queue(std::size_t capacity)
      : slots(std::bit_ceil(capacity)), mask(std::bit_ceil(capacity) - 1) {}

  bool try_enqueue(const Frame& f) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) > mask) return false;  // full
    slots[tail & mask] = f;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  bool try_dequeue(Frame& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;  // empty
    out = slots[head & mask];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  std::vector<Frame> slots;
  std::uint64_t mask;
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> head_{0};
};

struct SinkRunner::Wake {
  engine::Wakeup bell;
};

namespace {
constexpr std::size_t kBatchFrames = 256;  // frames per FrameSink::write call at most
}

SinkRunner::SinkRunner(FrameSink& sink, int producers, std::size_t capacity_frames)
    : sink_(sink), wake_(std::make_unique<Wake>()) {
  if (producers <= 0) throw std::invalid_argument("SinkRunner: producers must be > 0");
  if (capacity_frames == 0) throw std::invalid_argument("SinkRunner: capacity_frames must be > 0");
  for (int i = 0; i < producers; ++i) queues_.push_back(std::make_unique<Queue>(capacity_frames));
  batch_.resize(kBatchFrames);
}

SinkRunner::~SinkRunner() { stop(); }

void SinkRunner::start() {
  if (thread_.joinable()) throw std::logic_error("SinkRunner::start: already running");
  thread_ = std::thread([this] {
    rt::name_this_thread("jali-sink");
    run();
  });
}

std::string SinkRunner::set_fifo_priority(int priority) { return rt::set_fifo_priority(thread_, priority); }

void SinkRunner::stop() noexcept {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  wake_->bell.ring();
  thread_.join();
}

bool SinkRunner::try_push(int producer, const Frame& frame) noexcept {
  if (failed_.load(std::memory_order_relaxed) ||
      !queues_[static_cast<std::size_t>(producer)]->try_enqueue(frame)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

void SinkRunner::notify() noexcept { wake_->bell.ring(); }

std::uint64_t SinkRunner::queued(int producer) const noexcept {
  return queues_[static_cast<std::size_t>(producer)]->tail_.load(std::memory_order_relaxed);
}

bool SinkRunner::taken(int producer, std::uint64_t count) const noexcept {
  return queues_[static_cast<std::size_t>(producer)]->head_.load(std::memory_order_acquire) >= count;
}

std::optional<std::string> SinkRunner::error() const {
  if (!failed_.load(std::memory_order_acquire)) return std::nullopt;
  return error_;
}

bool SinkRunner::drain_once() noexcept {
  bool any = false;
  for (auto& queue : queues_) {
    std::size_t n = 0;
    while (n < batch_.size() && queue->try_dequeue(batch_[n])) ++n;
    if (n == 0) continue;
    any = true;
    if (failed_.load(std::memory_order_relaxed)) {
      dropped_.fetch_add(n, std::memory_order_relaxed);
      continue;
    }
    try {
      sink_.write(std::span<const Frame>(batch_.data(), n));
      written_.fetch_add(n, std::memory_order_relaxed);
    } catch (const std::exception& e) {
      error_ = e.what();
      dropped_.fetch_add(n, std::memory_order_relaxed);
      failed_.store(true, std::memory_order_release);
    }
  }
  return any;
}

void SinkRunner::run() noexcept {
  for (;;) {
    wake_->bell.wait();  // absorbs every notify that piled up: one drain pass serves them all
    while (drain_once()) {
    }
    if (stopping_.load(std::memory_order_acquire)) break;
  }
  // Producers have stopped (stop()'s contract): take the rest, then close.
  while (drain_once()) {
  }
  try {
    sink_.close();
  } catch (const std::exception& e) {
    if (!failed_.load(std::memory_order_relaxed)) {
      error_ = e.what();
      failed_.store(true, std::memory_order_release);
    }
  }
}

}  // namespace jali::sinks
