#pragma once
// How promptly this machine runs a real-time thread: the measure to set a deadline miss against.
//
// One probe thread per CPU (pinned), at a SCHED_FIFO priority above every thread it watches (so
// a busy worker cannot delay it and pass for a stall), sleeps to an
// absolute period (clock_nanosleep, TIMER_ABSTIME) and records how late each wake-up was, as
// cyclictest does. A wake-up later than `stall_threshold` is a platform stall: for that interval
// the machine ran no real-time thread of ours on that CPU: a hypervisor that took the vCPU away,
// an interrupt storm, a kernel that would not preempt. Nothing an engine does can meet a deadline
// shorter than a stall, so a run's deadline misses are read against the stalls seen meanwhile
// (explained_by_stalls()).
//
// Threads: start/stop and the accessors on the control thread; accessors after stop().
#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace jali::rt {

struct PlatformStall {
  int cpu = 0;
  std::int64_t expected_ns = 0;  // when the probe should have woken (steady_clock)
  std::int64_t woke_ns = 0;      // when it ran
};

// One wake-up of a probe thread.
struct WakeupReading {
  std::int64_t expected_ns = 0;  // when it asked to wake
  std::int64_t woke_ns = 0;      // when it ran
  std::int64_t cpu_held_ns = 0;  // CPU time the thread was charged since its previous wake-up
};

// The stall a wake-up shows, if any. Late by more than the threshold: the CPU was not given
// back in time, [expected, woke]. Charged more CPU time than the threshold: the thread was
// current but held (an interrupt, the hypervisor taking the vCPU, a kernel path that would not
// yield) for that long, just before now, [woke - held, woke]. The second catches a stall that
// begins right after a wake-up, which the lateness alone shows shortened by a whole period (a
// 1.9 ms stall every ~1.05 s on the CI VMs read as 0.9 ms late, under the 1 ms threshold).
std::optional<PlatformStall> stall_of(const WakeupReading& w, std::int64_t threshold_ns, int cpu) noexcept;

struct StallProbeConfig {
  double period_seconds = 0.001;
  double stall_threshold_seconds = 0.001;  // wake-ups later than this are stalls
  int realtime_priority = 0;               // SCHED_FIFO (0: normal scheduling)
  std::size_t max_stalls = 4096;           // kept per CPU; more are counted only
};

class PlatformStallProbe {
 public:
  explicit PlatformStallProbe(StallProbeConfig config = {});
  ~PlatformStallProbe();  // stop()
  PlatformStallProbe(const PlatformStallProbe&) = delete;
  PlatformStallProbe& operator=(const PlatformStallProbe&) = delete;

  void start();          // one thread per online CPU
  void stop() noexcept;  // joins

  // After stop().
  const std::vector<PlatformStall>& stalls() const noexcept { return stalls_; }  // by wake time
  std::uint64_t stall_count() const noexcept { return stall_count_; }           // kept + over max
  std::uint64_t wakeups() const noexcept { return wakeups_; }
  std::int64_t max_late_ns() const noexcept { return max_late_ns_; }  // the longest stall: late or held
  const std::string& scheduling() const noexcept { return scheduling_; }  // as Engine::scheduling()

 private:
  struct PerCpu;
  void run(PerCpu& p) noexcept;

  StallProbeConfig config_;
  std::vector<std::unique_ptr<PerCpu>> cpus_;
  std::atomic<bool> stopping_{false};
  std::vector<PlatformStall> stalls_;
  std::uint64_t stall_count_ = 0;
  std::uint64_t wakeups_ = 0;
  std::int64_t max_late_ns_ = 0;
  std::string scheduling_ = "normal";
};

// A deadline miss: the interval from its audio's arrival to its emission.
struct MissWindow {
  std::int64_t arrival_ns = 0;
  std::int64_t emit_ns = 0;
};

// How many of `misses` overlap a stall (any CPU) or the recovery after it: the platform held
// real-time threads off the CPU while that frame was due, or the worker was still working off
// the blocks that piled up meanwhile. The recovery is taken as long as the stall itself, which
// bounds the catch-up of a worker that is busy less than half the time. `stalls` in wake order.
std::uint64_t explained_by_stalls(std::span<const MissWindow> misses, std::span<const PlatformStall> stalls) noexcept;

}  // namespace jali::rt
