#include "tools/bench/cpu_holder.h"

#include <time.h>

#include <cmath>

#include "runtime/rt/cpu_affinity.h"
#include "runtime/rt/thread_name.h"
#include "runtime/rt/thread_priority.h"
#include "runtime/rt/wall_clock.h"

namespace jali::bench {

CpuHolder::CpuHolder(int cpu, double hold_seconds, double every_seconds)
    : cpu_(cpu), hold_ns_(std::llround(hold_seconds * 1e9)), every_ns_(std::llround(every_seconds * 1e9)) {}

CpuHolder::~CpuHolder() { stop(); }

void CpuHolder::start() {
  thread_ = std::thread([this] {
    rt::name_this_thread("jali-holder");
    run();
  });
  refused_ = rt::pin_thread(thread_, cpu_);
  const std::string fifo = rt::set_fifo_priority(thread_, 99);
  if (!fifo.empty()) refused_ += (refused_.empty() ? "" : "; ") + fifo;
}

void CpuHolder::stop() noexcept {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  thread_.join();
}

void CpuHolder::run() noexcept {
  // Holds start on a fixed schedule from the first one (every_ns_ apart), so a run of S seconds
  // has S / every holds whatever the spinning costs.
  std::int64_t next = rt::steady_now_ns() + every_ns_;
  while (!stopping_.load(std::memory_order_acquire)) {
    const timespec at{static_cast<time_t>(next / 1'000'000'000), static_cast<long>(next % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr);
    if (stopping_.load(std::memory_order_acquire)) break;
    const std::int64_t until = rt::steady_now_ns() + hold_ns_;
    while (rt::steady_now_ns() < until) {
    }
    holds_.fetch_add(1, std::memory_order_relaxed);
    next += every_ns_;
  }
}

}  // namespace jali::bench
