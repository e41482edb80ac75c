// The CPU latency QoS request (rt::CpuLatencyRequest): while it lives, the kernel's limit is at
// most what was asked and this process holds the device open; destroyed (also after a move), the
// file is closed, which is how the kernel withdraws a request. Other processes (a `jali bench`
// of another test) may hold requests of their own at the same time, so the limit is checked
// only from above. Needs root (the device is 0600), which CI has; elsewhere only the refusal is
// checked. rt::idle_halts_so_far shows the effect: with 0 µs held, no CPU halts.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <utility>

#include "runtime/rt/cpu_latency_request.h"
#include "runtime/rt/idle_halts.h"

using namespace jali;

namespace {

// Open files of this process on the CPU latency QoS device.
int open_requests() {
  int n = 0;
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd", ec))
    if (std::filesystem::read_symlink(fd.path(), ec) == "/dev/cpu_dma_latency") ++n;
  return n;
}

}  // namespace

TEST_CASE("cpu latency request: no request asks nothing", "[rt][cpu-latency]") {
  const int before = open_requests();
  const rt::CpuLatencyRequest none;
  CHECK_FALSE(none.granted());
  CHECK(none.refused().empty());
  CHECK(none.text() == "CPU latency QoS not requested");
  const rt::CpuLatencyRequest negative(-1);
  CHECK_FALSE(negative.granted());
  CHECK(negative.text() == "CPU latency QoS not requested");
  CHECK(open_requests() == before);
}

TEST_CASE("cpu latency request: the kernel holds the limit while the request lives", "[rt][cpu-latency]") {
  if (geteuid() != 0) {
    const rt::CpuLatencyRequest refused(0);
    CHECK_FALSE(refused.granted());
    CHECK(refused.text().find("not granted (/dev/cpu_dma_latency: ") != std::string::npos);
    WARN("not root: /dev/cpu_dma_latency cannot be opened for writing; the granted part is not run");
    return;
  }
  REQUIRE(open_requests() == 0);
  {
    rt::CpuLatencyRequest request(0);
    REQUIRE(request.granted());
    CHECK(request.text() == "CPU latency QoS 0 us (idle CPUs poll)");
    CHECK(rt::current_cpu_latency_limit_us() == 0);
    CHECK(open_requests() == 1);
    rt::CpuLatencyRequest moved = std::move(request);
    CHECK(moved.granted());
    CHECK_FALSE(request.granted());
    CHECK(open_requests() == 1);
    CHECK(rt::current_cpu_latency_limit_us() == 0);
  }
  CHECK(open_requests() == 0);
  {
    const rt::CpuLatencyRequest loose(150);
    CHECK(loose.granted());
    CHECK(loose.text() == "CPU latency QoS 150 us");
    const int limit = rt::current_cpu_latency_limit_us();
    CHECK(limit >= 0);
    CHECK(limit <= 150);
    CHECK(open_requests() == 1);
  }
  CHECK(open_requests() == 0);
}

TEST_CASE("cpu latency request: with 0 us held, idle CPUs do not halt", "[rt][cpu-latency]") {
  if (rt::idle_halts_so_far() < 0) {
    // Some VMs have no cpuidle driver: the figure then says "none" every time, never a count
    // that would read as zero halts.
    WARN("no cpuidle counters on this machine: checking that they are reported missing");
    std::error_code ec;
    CHECK_FALSE(std::filesystem::exists("/sys/devices/system/cpu/cpu0/cpuidle", ec));
    CHECK(rt::idle_halts_so_far() == -1);
    return;
  }
  if (geteuid() != 0) {
    WARN("not root: the request cannot be granted, not run");
    CHECK_FALSE(rt::CpuLatencyRequest(0).granted());
    return;
  }
  const rt::CpuLatencyRequest request(0);
  REQUIRE(request.granted());
  // cpuidle counts a halt when it ends: a CPU halted as the request came is woken by it and
  // counts that one halt once it runs again, which on a busy host can take a while.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::int64_t before = rt::idle_halts_so_far();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // this thread idles its CPU
  const std::int64_t after = rt::idle_halts_so_far();
  CHECK(after >= before);
  CHECK(after - before <= static_cast<std::int64_t>(std::thread::hardware_concurrency()));
}
