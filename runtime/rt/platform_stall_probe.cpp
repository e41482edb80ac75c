#include "runtime/rt/platform_stall_probe.h"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "runtime/rt/thread_cpu_clock.h"
#include "runtime/rt/thread_name.h"
#include "runtime/rt/thread_priority.h"
#include "runtime/rt/wall_clock.h"

namespace jali::rt {

struct PlatformStallProbe::PerCpu {
  int cpu = 0;
  std::vector<PlatformStall> stalls;  // reserved: the probe thread never allocates
  std::uint64_t stall_count = 0;
  std::uint64_t wakeups = 0;
  std::int64_t max_late_ns = 0;
  std::thread thread;
};

PlatformStallProbe::PlatformStallProbe(StallProbeConfig config) : config_(config) {
  if (!(config.period_seconds > 0.0 && config.period_seconds < 1.0))
    throw std::invalid_argument("stall probe: period must be in (0, 1) s");
  if (!(config.stall_threshold_seconds > 0.0)) throw std::invalid_argument("stall probe: threshold must be > 0");
}

PlatformStallProbe::~PlatformStallProbe() { stop(); }

void PlatformStallProbe::start() {
  if (!cpus_.empty()) throw std::logic_error("stall probe: already started");
  const unsigned n = std::max(1u, std::thread::hardware_concurrency());
  std::string refused;
  for (unsigned c = 0; c < n; ++c) {
    auto p = std::make_unique<PerCpu>();
    p->cpu = static_cast<int>(c);
    p->stalls.reserve(config_.max_stalls);
    PerCpu& ref = *p;
    p->thread = std::thread([this, &ref] {
      rt::name_this_thread("jali-probe");
      run(ref);
    });
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(c, &set);
    pthread_setaffinity_np(p->thread.native_handle(), sizeof set, &set);  // best effort
    if (config_.realtime_priority > 0 && refused.empty())
      refused = set_fifo_priority(p->thread, config_.realtime_priority);
    cpus_.push_back(std::move(p));
  }
  if (config_.realtime_priority > 0)
    scheduling_ = scheduling_text(config_.realtime_priority, refused);
}

std::optional<PlatformStall> stall_of(const WakeupReading& w, std::int64_t threshold_ns, int cpu) noexcept {
  if (w.woke_ns - w.expected_ns > threshold_ns) return PlatformStall{cpu, w.expected_ns, w.woke_ns};
  if (w.cpu_held_ns > threshold_ns) return PlatformStall{cpu, w.woke_ns - w.cpu_held_ns, w.woke_ns};
  return std::nullopt;
}

void PlatformStallProbe::run(PerCpu& p) noexcept {
  const auto period = static_cast<std::int64_t>(std::llround(config_.period_seconds * 1e9));
  const auto threshold = static_cast<std::int64_t>(std::llround(config_.stall_threshold_seconds * 1e9));
  std::int64_t next = steady_now_ns() + period;
  std::int64_t cpu_before = thread_cpu_ns();
  while (!stopping_.load(std::memory_order_acquire)) {
    timespec ts{static_cast<time_t>(next / 1000000000), static_cast<long>(next % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    const std::int64_t now = steady_now_ns();
    const std::int64_t cpu_now = thread_cpu_ns();
    const WakeupReading w{next, now, cpu_now - cpu_before};
    cpu_before = cpu_now;
    ++p.wakeups;
    p.max_late_ns = std::max({p.max_late_ns, w.woke_ns - w.expected_ns, w.cpu_held_ns});
    if (const auto stall = stall_of(w, threshold, p.cpu)) {
      ++p.stall_count;
      if (p.stalls.size() < p.stalls.capacity()) p.stalls.push_back(*stall);
    }
    next += period;
    if (next < now) next = now + period;  // after a stall, resume the period from now
  }
}

void PlatformStallProbe::stop() noexcept {
  if (cpus_.empty() || !cpus_.front()->thread.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  stalls_.clear();
  for (auto& p : cpus_) {
    p->thread.join();
    stalls_.insert(stalls_.end(), p->stalls.begin(), p->stalls.end());
    stall_count_ += p->stall_count;
    wakeups_ += p->wakeups;
    max_late_ns_ = std::max(max_late_ns_, p->max_late_ns);
  }
  std::sort(stalls_.begin(), stalls_.end(),
            [](const PlatformStall& a, const PlatformStall& b) { return a.woke_ns < b.woke_ns; });
}

std::uint64_t explained_by_stalls(std::span<const MissWindow> misses, std::span<const PlatformStall> stalls) noexcept {
  std::int64_t longest = 0;
  for (const PlatformStall& s : stalls) longest = std::max(longest, s.woke_ns - s.expected_ns);
  std::uint64_t explained = 0;
  for (const MissWindow& m : misses) {
    // A stall covers [expected, woke + (woke - expected)]. Sorted by wake time, the candidates
    // woke no earlier than arrival - longest and no later than emit + longest.
    auto it = std::lower_bound(stalls.begin(), stalls.end(), m.arrival_ns - longest,
                               [](const PlatformStall& s, std::int64_t t) { return s.woke_ns < t; });
    for (; it != stalls.end() && it->woke_ns <= m.emit_ns + longest; ++it) {
      const std::int64_t covered_end = it->woke_ns + (it->woke_ns - it->expected_ns);
      if (it->expected_ns <= m.emit_ns && covered_end >= m.arrival_ns) {
        ++explained;
        break;
      }
    }
  }
  return explained;
}

}  // namespace jali::rt
