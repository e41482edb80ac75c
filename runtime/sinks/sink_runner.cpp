#include "runtime/sinks/sink_runner.h"

#include <algorithm>
#include <bit>
#include <exception>
#include <stdexcept>

#include "runtime/rt/spsc_ring.h"
#include "runtime/rt/thread_name.h"
#include "runtime/rt/thread_priority.h"
#include "runtime/rt/wakeup.h"

namespace jali::sinks {

// One worker's frames (producer: that worker; consumer: the sink thread).
struct SinkRunner::Queue {
  explicit Queue(std::size_t capacity) : ring(std::bit_ceil(capacity)) {}
  rt::SpscRing<Frame> ring;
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
      !queues_[static_cast<std::size_t>(producer)]->ring.try_push(frame)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

void SinkRunner::notify() noexcept { wake_->bell.ring(); }

std::uint64_t SinkRunner::queued(int producer) const noexcept {
  return queues_[static_cast<std::size_t>(producer)]->ring.pushed();
}

bool SinkRunner::taken(int producer, std::uint64_t count) const noexcept {
  return queues_[static_cast<std::size_t>(producer)]->ring.popped() >= count;
}

std::optional<std::string> SinkRunner::error() const {
  if (!failed_.load(std::memory_order_acquire)) return std::nullopt;
  return error_;
}

bool SinkRunner::drain_once() noexcept {
  bool any = false;
  for (auto& queue : queues_) {
    const std::size_t n = queue->ring.pop(batch_);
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
