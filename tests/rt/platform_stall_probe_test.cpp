// The platform stall probe: its wake-up statistics, and which deadline misses a stall explains.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "runtime/rt/platform_stall_probe.h"

using namespace jali::rt;

TEST_CASE("a deadline miss is explained by a stall, or its recovery, overlapping its window", "[rt][stall]") {
  // Stalls: [100, 150] on cpu 0, [400, 420] on cpu 1, sorted by wake time; each covers its
  // recovery too (as long again): [100, 200] and [400, 440].
  const std::vector<PlatformStall> stalls{{0, 100, 150}, {1, 400, 420}};
  const std::vector<MissWindow> inside{{90, 120}};     // overlaps the first
  const std::vector<MissWindow> straddle{{140, 300}};  // arrives during the first
  const std::vector<MissWindow> recovery{{190, 260}};  // arrives while the first is worked off
  const std::vector<MissWindow> covers{{350, 500}};    // the second lies inside it
  const std::vector<MissWindow> between{{210, 390}};   // touches none
  const std::vector<MissWindow> after{{450, 480}};
  CHECK(explained_by_stalls(recovery, stalls) == 1);
  CHECK(explained_by_stalls(inside, stalls) == 1);
  CHECK(explained_by_stalls(straddle, stalls) == 1);
  CHECK(explained_by_stalls(covers, stalls) == 1);
  CHECK(explained_by_stalls(between, stalls) == 0);
  CHECK(explained_by_stalls(after, stalls) == 0);
  const std::vector<MissWindow> all{{90, 120}, {210, 390}, {350, 500}, {450, 480}};
  CHECK(explained_by_stalls(all, stalls) == 2);
  CHECK(explained_by_stalls(all, {}) == 0);
}

TEST_CASE("a wake-up shows a stall by its lateness, or by CPU time it was charged but did not use", "[rt][stall]") {
  const std::int64_t threshold = 1000;
  // On time, a few units of own work: no stall.
  CHECK_FALSE(stall_of({10000, 10020, 5}, threshold, 0).has_value());
  // Late by more than the threshold: the stall is [expected, woke].
  const auto late = stall_of({10000, 11500, 5}, threshold, 1);
  REQUIRE(late.has_value());
  CHECK(late->cpu == 1);
  CHECK(late->expected_ns == 10000);
  CHECK(late->woke_ns == 11500);
  // Held right after the previous wake-up for 1900 while the period was 1000: it reads only 900
  // late, but the thread was charged 1900 of CPU time: the stall is the 1900 before now.
  const auto held = stall_of({10000, 10900, 1900}, threshold, 0);
  REQUIRE(held.has_value());
  CHECK(held->expected_ns == 10900 - 1900);
  CHECK(held->woke_ns == 10900);
  // Exactly at the threshold is not a stall (strictly later / more).
  CHECK_FALSE(stall_of({10000, 11000, 1000}, threshold, 0).has_value());
}

TEST_CASE("the stall probe wakes on its period and reports its scheduling", "[rt][stall]") {
  StallProbeConfig c;
  c.period_seconds = 0.001;
  c.stall_threshold_seconds = 0.002;
  c.realtime_priority = 10;
  PlatformStallProbe probe(c);
  const auto t0 = std::chrono::steady_clock::now();
  probe.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  probe.stop();
  // The probes run from start() until stop() has joined them: 300 ms, plus however late this
  // thread woke from its sleep (tens of ms on a loaded machine) and the join.
  const double ran_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
  std::printf("\nstall probe: %llu wake-ups on %u CPU(s) in %.1f ms, latest %.3f ms, %llu stall(s) > 2 ms; threads %s\n",
              static_cast<unsigned long long>(probe.wakeups()), cpus, ran_ms, probe.max_late_ns() * 1e-6,
              static_cast<unsigned long long>(probe.stall_count()), probe.scheduling().c_str());
  // ~300 per CPU; a loaded machine may lose some to stalls, never gain: at most one a period
  // (1 ms) of the time the probes ran, plus 10.
  CHECK(probe.wakeups() >= 50 * cpus);
  CHECK(static_cast<double>(probe.wakeups()) <= (ran_ms + 10.0) * cpus);
  CHECK(probe.stall_count() >= probe.stalls().size());
  for (std::size_t i = 1; i < probe.stalls().size(); ++i)
    CHECK(probe.stalls()[i - 1].woke_ns <= probe.stalls()[i].woke_ns);
  for (const PlatformStall& s : probe.stalls()) CHECK(s.woke_ns - s.expected_ns > 2'000'000);
}
