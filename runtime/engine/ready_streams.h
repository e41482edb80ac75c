#pragma once
// A worker's inbox: which of its streams have new input, and the doorbell that wakes it.
//
// Producers (audio threads, phoneme/control ingest, end of input) call mark(slot) after handing
// over their data; the worker then services only the streams marked since its last pass instead
// of scanning every stream it owns. One bit per stream: marking a stream that is already marked
// costs one atomic OR and no wake-up, so a burst of pushes to one stream (or to many streams on
// one worker) wakes the worker once.
//
// Ordering: mark() is a release RMW on the stream's word; take() clears words with an acquire
// exchange. Whatever a producer wrote before mark() is visible to the worker when it services the
// slot. A mark landing after take() cleared its word sets the bit anew and rings again, so no
// input is ever left unserviced.
//
// Threads: add_slot() on the control thread before any mark(); mark() from any thread (never
// allocates, locks or blocks: one fetch_or, plus a semaphore post only when the worker sleeps);
// wait()/take() on the owning worker only.
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "runtime/engine/wakeup.h"

namespace jali::engine {

class ReadyStreams {
 public:
  // Control thread: a new slot (0, 1, ...). Grows the bitmap; not after the worker started.
  std::uint32_t add_slot() {
    const auto slot = static_cast<std::uint32_t>(slots_);
    ++slots_;
    const std::size_t words = (slots_ + 63) / 64;
    if (words > words_) {
      auto grown = std::make_unique<std::atomic<std::uint64_t>[]>(words);
      for (std::size_t i = 0; i < words_; ++i) grown[i].store(bits_[i].load());
      for (std::size_t i = words_; i < words; ++i) grown[i].store(0);
      bits_ = std::move(grown);
      words_ = words;
    }
    return slot;
  }
  std::size_t slots() const noexcept { return slots_; }

  // Any thread.
  void mark(std::uint32_t slot) noexcept {
    const std::uint64_t bit = std::uint64_t{1} << (slot % 64);
    if ((bits_[slot / 64].fetch_or(bit, std::memory_order_acq_rel) & bit) == 0) bell_.ring();
  }
  // Any thread: wakes the worker without marking a stream (stop).
  void ring() noexcept { bell_.ring(); }

  // Worker: sleeps until something was marked or rung.
  void wait() noexcept { bell_.wait(); }
  // Worker: calls fn(slot) for every slot marked since the last take, in slot order, clearing
  // the marks first (a stream marked again while fn runs is taken by the next pass).
  template <typename Fn>
  void take(Fn&& fn) noexcept {
    for (std::size_t w = 0; w < words_; ++w) {
      if (bits_[w].load(std::memory_order_relaxed) == 0) continue;
      std::uint64_t marked = bits_[w].exchange(0, std::memory_order_acq_rel);
      while (marked != 0) {
        const int b = std::countr_zero(marked);
        marked &= marked - 1;
        fn(static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(b)));
      }
    }
  }

 private:
  std::unique_ptr<std::atomic<std::uint64_t>[]> bits_;
  std::size_t words_ = 0;
  std::size_t slots_ = 0;
  // Short spin before sleeping: a worker woken once per device period gains nothing from
  // burning its core for the 10 000-iteration default, and its neighbours (sink, feeder) lose.
  Wakeup bell_{kWorkerSpins};
  static constexpr int kWorkerSpins = 256;
};

}  // namespace jali::engine
