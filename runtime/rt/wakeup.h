#pragma once
// A thread's doorbell: producers ring it after handing over work, the owner sleeps on it while
// there is none (no polling). A moodycamel::LightweightSemaphore: ring() is an atomic increment,
// plus a futex/semaphore post only when the owner is asleep; it never allocates, locks or blocks,
// so the audio thread may ring it.
// lightweightsemaphore.h relies on concurrentqueue.h for its macros and <cassert>.
#include <concurrentqueue.h>
#include <lightweightsemaphore.h>

#include <chrono>
#include <cstdint>

namespace jali::engine {

class Wakeup {
 public:
  // `spins`: how long wait() spins on the count before it sleeps in the kernel (moodycamel's
  // default 10 000 suits a consumer that expects work within microseconds).
  explicit Wakeup(int spins = 10000) : sem_(0, spins) {}

  // Any thread.
  void ring() noexcept { sem_.signal(); }
  // Owner thread: sleeps until rung (at least once since the last wait), then absorbs every
  // ring that piled up, so one wake serves them all.
  void wait() noexcept {
    sem_.wait();
    absorb();
  }
  // As wait(), giving up after `timeout`. True if rung.
  bool wait_for(std::chrono::microseconds timeout) noexcept {
    if (!sem_.wait(static_cast<std::int64_t>(timeout.count()))) return false;
    absorb();
    return true;
  }

 private:
  void absorb() noexcept {
    while (sem_.tryWaitMany(1 << 20) > 0) {
    }
  }

  moodycamel::LightweightSemaphore sem_;
};

}  // namespace jali::engine
