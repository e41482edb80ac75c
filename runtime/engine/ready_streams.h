#pragma once
// A worker's inbox: which of its streams have new input, and the doorbell that wakes it. (The
// as-fast-as-possible replay keeps one too, of the streams the workers have drained.)
//
// Producers (audio threads, phoneme/control ingest, end of input) call mark(slot) after handing
// over data the worker must act on (an audio block only at the stream's wake point,
// StreamInput::push_audio); the worker then services only the streams marked since its last pass instead
// of scanning every stream it owns. One bit per stream: marking a stream that is already marked
// costs one atomic OR and no wake-up, so a burst of pushes to one stream (or to many streams on
// one worker) wakes the worker once.
//
// Ordering: mark() is a release RMW on the stream's word; take() claims each marked slot by
// clearing its bit with an acquire RMW just before serving it. Whatever a producer wrote before
// mark() is visible to the worker when it services the slot. A mark landing after its bit was
// cleared sets it anew and rings again, so no input is ever left unserviced. Claiming slot by
// slot, not a word of 64 at a time, keeps the marks a worker has not reached yet visible: if the
// host takes its CPU in the middle of a pass, a helper can still take them.
//
// Threads: add_slot() and set_helpers() on the control thread before any mark(); mark() from any
// thread (never allocates, locks or blocks: one fetch_or, plus a semaphore post only when the
// worker sleeps, and while marks are pending a clock read, unless the caller passes the time it
// already has: an audio block's arrival stamp);
// wait() on the owning worker only; take() on the owner or on a worker helping it (work
// stealing: each marked slot goes to exactly one of them, whichever clears its bit first).
//
// Work stealing needs to know when the owner has stopped taking: pending_since_ns() is the
// steady-clock time of the first mark after the last take (0: nothing marked since). A worker
// whose CPU the host holds, or that is deep in a long pass, leaves it growing. A helper notices
// after its own passes; one whose own streams are quiet has no passes and sleeps, so mark() also
// rings the helpers (set_helpers) once the marks have waited longer than the stealing threshold.
#include <atomic>
#include <bit>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "runtime/rt/wakeup.h"
#include "runtime/rt/wall_clock.h"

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

  // Control thread, before any mark(): the inboxes of the workers that help this one, rung by
  // mark() while marks have waited `stuck_after_ns` or longer (the steal threshold).
  void set_helpers(std::vector<ReadyStreams*> helpers, std::int64_t stuck_after_ns) {
    helpers_ = std::move(helpers);
    stuck_after_ns_ = stuck_after_ns;
  }

  // Any thread.
  void mark(std::uint32_t slot) noexcept { mark(slot, 0); }
  // As mark(), with the steady-clock time now (0: read it here if needed). A producer that
  // stamped its data just before saves the clock reads: on a VM's kvm-clock each one costs a few
  // hundred ns, and the as-fast-as-possible replay marks every block.
  void mark(std::uint32_t slot, std::int64_t now_ns) noexcept {
    LazyNow now{now_ns};
    if (set_bit(slot, now)) bell_.ring();
    if (!helpers_.empty()) call_helpers_if_stuck(now);
  }
  // The owner, for a slot it could not serve this pass (a helper was serving it, or the sinks had
  // not yet taken the helper's frames of it): marked again
  // without ringing, so the owner does not spin on its own doorbell; it retries on a short timed
  // wait instead (Worker::run).
  void remark(std::uint32_t slot) noexcept {
    LazyNow now{0};
    set_bit(slot, now);
  }
  // Any thread: wakes the worker without marking a stream (stop).
  void ring() noexcept { bell_.ring(); }

  // Worker: sleeps until something was marked or rung.
  void wait() noexcept { bell_.wait(); }
  // Worker: as wait(), giving up after `timeout`. True if rung.
  bool wait_for(std::chrono::microseconds timeout) noexcept { return bell_.wait_for(timeout); }
  // Worker: calls fn(slot) for every slot marked when the pass reached its word, in slot order,
  // clearing each mark just before its fn (a stream marked again while fn runs is taken by the
  // next pass). An owner and a helper taking at once each get a slot's mark exactly once.
  template <typename Fn>
  void take(Fn&& fn) noexcept {
    pending_since_ns_.store(0, std::memory_order_relaxed);
    for (std::size_t w = 0; w < words_; ++w) {
      std::uint64_t marked = bits_[w].load(std::memory_order_relaxed);
      while (marked != 0) {
        const int b = std::countr_zero(marked);
        marked &= marked - 1;
        const std::uint64_t bit = std::uint64_t{1} << b;
        if ((bits_[w].fetch_and(~bit, std::memory_order_acq_rel) & bit) == 0) continue;  // a helper has it
        fn(static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(b)));
      }
    }
  }

  // Any thread: when the first mark since the last take landed (steady clock, ns), 0 if none.
  // May read a little early or late (a mark racing a take): it steers helping, not correctness.
  std::int64_t pending_since_ns() const noexcept { return pending_since_ns_.load(std::memory_order_relaxed); }

 private:
  // The steady-clock time of one mark: the caller's, or read once, when first needed (a mark
  // that notes the pending time and then checks for a stuck owner reads the clock once, not twice).
  struct LazyNow {
    std::int64_t ns;
    std::int64_t get() noexcept {
      if (ns == 0) ns = rt::steady_now_ns();
      return ns;
    }
  };

  // True if the bit was clear (the caller rings). The first mark after a take notes the time:
  // one clock read per owner pass at most, not one per mark.
  bool set_bit(std::uint32_t slot, LazyNow& now) noexcept {
    const std::uint64_t bit = std::uint64_t{1} << (slot % 64);
    if ((bits_[slot / 64].fetch_or(bit, std::memory_order_acq_rel) & bit) != 0) return false;
    if (pending_since_ns_.load(std::memory_order_relaxed) == 0) {
      std::int64_t none = 0;
      pending_since_ns_.compare_exchange_strong(none, now.get(), std::memory_order_relaxed);
    }
    return true;
  }

  // The owner has left marks waiting past the threshold: wake the helpers, which may be asleep
  // with nothing of their own to do. A clock read only while something is pending; a ring of a
  // helper that is awake is one atomic increment.
  void call_helpers_if_stuck(LazyNow& now) noexcept {
    const std::int64_t since = pending_since_ns_.load(std::memory_order_relaxed);
    if (since == 0 || now.get() - since < stuck_after_ns_) return;
    for (ReadyStreams* helper : helpers_) helper->ring();
  }

  std::unique_ptr<std::atomic<std::uint64_t>[]> bits_;
  std::size_t words_ = 0;
  std::size_t slots_ = 0;
  // Short spin before sleeping: a worker woken once per device period gains nothing from
  // burning its core for the 10 000-iteration default, and its neighbours (sink, feeder) lose.
  Wakeup bell_{kWorkerSpins};
  std::atomic<std::int64_t> pending_since_ns_{0};
  std::vector<ReadyStreams*> helpers_;
  std::int64_t stuck_after_ns_ = 0;
  static constexpr int kWorkerSpins = 256;
};

}  // namespace jali::engine
