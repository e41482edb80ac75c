#pragma once
// A disturbance for `jali bench --hold-cpu`: a thread pinned to one CPU, at the highest
// SCHED_FIFO priority, that spins for `hold` every `every`. To the engine's threads on that CPU it
// is what a host taking the vCPU away is (nothing else runs there meanwhile), but on purpose and
// on a known schedule, so the engine's answer (work stealing) can be measured side by side
// instead of waiting for the host's own stalls. With the workers pinned (EngineConfig::pin_workers)
// the held worker cannot move away either.
//
// Threads: start()/stop() on the control thread.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

namespace jali::bench {

class CpuHolder {
 public:
  CpuHolder(int cpu, double hold_seconds, double every_seconds);
  ~CpuHolder();  // stop()
  CpuHolder(const CpuHolder&) = delete;
  CpuHolder& operator=(const CpuHolder&) = delete;

  void start();
  void stop() noexcept;
  // After start(): "" or why the thread is not pinned or not at SCHED_FIFO 99 (it then holds less).
  const std::string& refused() const noexcept { return refused_; }
  std::uint64_t holds() const noexcept { return holds_.load(std::memory_order_relaxed); }
  int cpu() const noexcept { return cpu_; }

 private:
  void run() noexcept;

  int cpu_;
  std::int64_t hold_ns_, every_ns_;
  std::string refused_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> holds_{0};
  std::thread thread_;
};

}  // namespace jali::bench
