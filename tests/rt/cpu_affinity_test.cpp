// Pinning a thread to one CPU (rt::pin_thread), which `jali bench --hold-cpu` needs so that a
// held worker cannot move away from the held CPU.
#include <catch2/catch.hpp>

#include <sched.h>

#include <atomic>
#include <thread>

#include "runtime/rt/cpu_affinity.h"

using namespace jali;

TEST_CASE("cpu affinity: usable CPUs wrap around, and a pinned thread runs only there", "[rt][affinity]") {
  const int n = rt::usable_cpu_count();
  REQUIRE(n >= 1);
  CHECK(rt::usable_cpu(n) == rt::usable_cpu(0));
  const int cpu = rt::usable_cpu(1);
  std::atomic<bool> pinned{false}, done{false};
  std::atomic<int> ran_on{-1}, allowed{-1};
  std::thread t([&] {
    while (!pinned.load()) std::this_thread::yield();
    std::this_thread::yield();  // the next time slice is on the pinned CPU
    ran_on = sched_getcpu();
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) allowed = CPU_COUNT(&set);
    done = true;
  });
  CHECK(rt::pin_thread(t, cpu).empty());
  pinned = true;
  t.join();
  CHECK(done.load());
  CHECK(allowed.load() == 1);
  CHECK(ran_on.load() == cpu);
  std::thread u([] {});
  CHECK(rt::pin_thread(u, -1).find("out of range") != std::string::npos);
  u.join();
}
