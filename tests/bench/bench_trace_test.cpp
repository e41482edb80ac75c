// bench::summarise_trace and write_trace_csv on a hand-made trace: misses grouped into bursts per
// worker, each burst counted under what overlaps it (stall, off-CPU pass, slow feeder tick, or
// none); the CSV has every record, sorted, in ms since the origin.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "tools/bench/bench_trace.h"

using namespace jali;

namespace {
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kOrigin = 1'000 * kMs;
constexpr std::int64_t kDeadline = 2 * kMs;

std::int64_t at(double ms) { return kOrigin + static_cast<std::int64_t>(ms * 1e6); }

// Worker 0 misses in three bursts: at 100 ms (a platform stall then), at 200 ms (worker 1 lost
// its CPU in a pass then) and at 300 ms (nothing else); worker 1 one miss at 400 ms, when a
// feeder tick ran 1 ms.
bench::BenchTrace example() {
  bench::BenchTrace t;
  t.origin_ns = kOrigin;
  t.workers.resize(2);
  auto& w0 = t.workers[0];
  auto& w1 = t.workers[1];
  for (double ms : {100.0, 100.4, 100.9})
    w0.misses.push_back({at(ms - 2.5), at(ms)});
  for (double ms : {200.0, 200.2}) w0.misses.push_back({at(ms - 2.1), at(ms)});
  w0.misses.push_back({at(297.0), at(300.0)});
  w1.misses.push_back({at(397.5), at(400.0)});
  // Passes: ordinary ones everywhere, one of worker 1 from 198 to 199 ms charged 0.1 ms of CPU.
  for (double ms = 0; ms < 500; ms += 5) {
    w0.passes.push_back({at(ms), at(ms + 0.05), 50'000, 2, 0});
    if (ms == 195) {
      w1.passes.push_back({at(198.0), at(199.0), 100'000, 3, 1});
      continue;
    }
    w1.passes.push_back({at(ms + 1), at(ms + 1.05), 49'000, 2, 0});
  }
  // Ticks every 0.5 ms, one from 398 to 399 ms (the one due at 398.5 waits for it).
  for (double ms = 0; ms < 500; ms += 0.5) {
    if (ms == 398.5) continue;
    const double length = ms == 398.0 ? 1.0 : 0.04;
    t.ticks.push_back({at(ms), at(ms + length), 40});
  }
  t.stalls.push_back({1, at(98.0), at(99.5)});
  return t;
}
}  // namespace

TEST_CASE("a trace summary groups each worker's misses into bursts and counts what overlaps them", "[bench][trace]") {
  const bench::TraceSummary s = bench::summarise_trace(example(), kDeadline);
  CHECK(s.passes == 200);
  CHECK(s.ticks == 999);
  CHECK(s.misses == 7);
  CHECK(s.not_recorded == 0);
  CHECK(s.bursts == 4);
  CHECK(s.largest_burst == 3);
  CHECK(s.bursts_in_stall == 1);
  CHECK(s.bursts_worker_off_cpu == 1);
  CHECK(s.bursts_slow_feeder_tick == 1);
  CHECK(s.bursts_slow_services == 0);
  CHECK(s.bursts_unexplained == 1);
  CHECK(s.service_cpu_median_ns == Approx(25'000.0));
  CHECK(s.longest_off_cpu_pass_ns == 900'000);
  CHECK(s.longest_feeder_tick_ns == 1'000'000);
}

TEST_CASE("a trace summary does not blame what is shorter than a quarter of the deadline", "[bench][trace]") {
  bench::BenchTrace t = example();
  // The same trace against a 10 ms deadline: the 1 ms off-CPU pass and the 1 ms tick no longer
  // count; the stall still does (it is the probe's own threshold that made it one).
  const bench::TraceSummary s = bench::summarise_trace(t, 10 * kMs);
  CHECK(s.bursts == 4);
  CHECK(s.bursts_in_stall == 1);
  CHECK(s.bursts_worker_off_cpu == 0);
  CHECK(s.bursts_slow_feeder_tick == 0);
  CHECK(s.bursts_unexplained == 3);
}

TEST_CASE("a trace summary counts a burst under every overlap, and a slow tick just before its arrivals",
          "[bench][trace]") {
  bench::BenchTrace t;
  t.origin_ns = kOrigin;
  t.workers.resize(2);
  // The feeder ran 3 ms and ended just before the next tick stamped the burst's blocks; worker 1
  // was off its CPU for 2 ms of a pass meanwhile.
  t.ticks.push_back({at(497.0), at(500.1), 300});
  t.ticks.push_back({at(500.2), at(500.25), 200});
  t.workers[1].passes.push_back({at(499.5), at(502.5), 1'000'000, 150, 40});
  for (double ms : {502.3, 502.5}) t.workers[0].misses.push_back({at(500.2), at(ms)});
  const bench::TraceSummary s = bench::summarise_trace(t, kDeadline);
  CHECK(s.bursts == 1);
  CHECK(s.bursts_in_stall == 0);
  CHECK(s.bursts_worker_off_cpu == 1);
  CHECK(s.bursts_slow_feeder_tick == 1);
  CHECK(s.bursts_unexplained == 0);
  // More than a deadline before the arrivals, the same tick is not counted.
  t.ticks[0] = {at(494.0), at(498.1), 300};
  t.workers[1].passes.clear();
  const bench::TraceSummary later = bench::summarise_trace(t, kDeadline);
  CHECK(later.bursts_slow_feeder_tick == 0);
  CHECK(later.bursts_unexplained == 1);
}

TEST_CASE("a trace summary counts a burst during a pass whose services cost twice the median", "[bench][trace]") {
  bench::BenchTrace t;
  t.origin_ns = kOrigin;
  t.workers.resize(1);
  auto& w = t.workers[0];
  // Passes of 10 us per service, then one on its CPU throughout at 33 us per service.
  for (double ms = 0; ms < 600; ms += 5) w.passes.push_back({at(ms), at(ms + 0.04), 40'000, 4, 0});
  w.passes.push_back({at(600.0), at(601.0), 1'000'000, 30, 0});
  w.misses.push_back({at(598.5), at(600.9)});
  const bench::TraceSummary s = bench::summarise_trace(t, kDeadline);
  CHECK(s.service_cpu_median_ns == Approx(10'000.0));
  CHECK(s.bursts == 1);
  CHECK(s.bursts_slow_services == 1);
  CHECK(s.bursts_worker_off_cpu == 0);
  CHECK(s.bursts_unexplained == 0);
  // The same pass at 15 us per service (under twice the median) explains nothing.
  w.passes.back().services = 66;
  CHECK(bench::summarise_trace(t, kDeadline).bursts_unexplained == 1);
}

TEST_CASE("a trace summary counts what the logs could not keep", "[bench][trace]") {
  bench::BenchTrace t = example();
  t.workers[0].passes_over = 5;
  t.workers[1].misses_over = 2;
  t.ticks_over = 1;
  t.stalls_over = 3;
  CHECK(bench::summarise_trace(t, kDeadline).not_recorded == 11);
  const bench::TraceSummary empty = bench::summarise_trace(bench::BenchTrace{}, kDeadline);
  CHECK(empty.bursts == 0);
  CHECK(empty.passes == 0);
}

TEST_CASE("the trace CSV has every record, sorted by its start, in ms since the origin", "[bench][trace]") {
  const bench::BenchTrace t = example();
  std::ostringstream out;
  bench::write_trace_csv(t, out);
  std::istringstream in(out.str());
  std::string line;
  REQUIRE(std::getline(in, line));
  CHECK(line == "kind,who,begin_ms,end_ms,cpu_ms,count,helped");
  std::size_t passes = 0, ticks = 0, misses = 0, stalls = 0;
  double previous = -1.0;
  bool sorted = true;
  std::vector<std::string> notable;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string field; std::getline(ss, field, ',');) f.push_back(field);
    REQUIRE(f.size() == 7);
    const double begin = std::stod(f[2]);
    sorted = sorted && begin >= previous;
    previous = begin;
    if (f[0] == "pass") ++passes;
    if (f[0] == "tick") ++ticks;
    if (f[0] == "miss") ++misses;
    if (f[0] == "stall") ++stalls;
    if (f[0] == "stall" || (f[0] == "pass" && f[2] == "198.000") || (f[0] == "miss" && f[1] == "work1")) notable.push_back(line);
  }
  CHECK(sorted);
  CHECK(passes == 200);
  CHECK(ticks == 999);
  CHECK(misses == 7);
  CHECK(stalls == 1);
  CHECK(notable == std::vector<std::string>{"stall,cpu1,98.000,99.500,,1,0", "pass,work1,198.000,199.000,0.100,3,1",
                                            "miss,work1,397.500,400.000,,1,0"});
}
