#pragma once
// A request to the kernel's CPU latency QoS (/dev/cpu_dma_latency): while it is held, an idle
// CPU only enters idle states it can leave within the requested time; 0 µs makes it poll
// instead of halting.
//
// Why: an idle CPU that halts has to be woken for the next timer or doorbell, and on a virtual
// machine that is an exit to the host and back, after which the thread finds its caches cold.
// This VM (cpuidle haltpoll, guest_halt_poll_ns=0) halts at once: 20 real-time streams on 2
// workers cost 6.6 ms of worker CPU per stream-second halting, 3.3 polling; 400 streams 2.2
// against 1.7 (docs/bench.md). cyclictest asks for 0 µs by default for the same
// reason.
//
// Cost: idle CPUs spin while the request is held (power; on a VM, the host's CPU time), so it is
// for real-time runs: `jali bench` holds one in real time, `jali live` and `jali stream` on
// request (--cpu-latency).
//
// The kernel keeps the request while the file stays open and drops it when it is closed, also
// when the process dies. Opening it needs root (the device is 0600).
//
// Threads: the control thread; hold it around the run.
#include <string>

namespace jali::rt {

class CpuLatencyRequest {
 public:
  // No request.
  CpuLatencyRequest() = default;
  // microseconds >= 0: asks for that latency; < 0: no request.
  explicit CpuLatencyRequest(int microseconds);
  ~CpuLatencyRequest();
  CpuLatencyRequest(CpuLatencyRequest&& other) noexcept;
  CpuLatencyRequest& operator=(CpuLatencyRequest&& other) noexcept;
  CpuLatencyRequest(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest& operator=(const CpuLatencyRequest&) = delete;

  bool granted() const noexcept { return fd_ >= 0; }
  int microseconds() const noexcept { return microseconds_; }
  // Why a request was not granted (empty if granted or none asked).
  const std::string& refused() const noexcept { return refused_; }
  // For a report: "CPU latency QoS 0 us (idle CPUs poll)", "... not granted (why)", or
  // "CPU latency QoS not requested".
  std::string text() const;

 private:
  void release() noexcept;

  int fd_ = -1;
  int microseconds_ = -1;
  std::string refused_;
};

// The latency the kernel currently grants idle CPUs (the strictest request held by anyone), in
// µs, or -1 if it cannot be read.
int current_cpu_latency_limit_us() noexcept;

}  // namespace jali::rt
