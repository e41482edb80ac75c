#pragma once
// `jali bench --trace FILE`: what the real-time threads did over a run, to read a deadline miss
// against. The workers' service passes (wall interval, CPU time charged, streams served), the
// replay feeder's ticks (the simulated devices' pushes), the deadline misses each worker emitted
// and the platform probe's stalls, all on the steady clock.
//
// summarise_trace() groups each worker's misses into bursts and counts the bursts that overlap
// each of: a platform stall or its recovery (the probe was held too); a pass of any worker that
// was off its CPU (wall time not charged to it) for a quarter of the deadline or more; a feeder
// tick of a quarter of the deadline or more, from a deadline before the burst's first arrival
// on (the simulated devices' thread, above the workers, held a CPU, and the blocks it pushed
// late come due together); a pass of any worker that ran a quarter of the deadline on its CPU
// at kSlowServiceFactor times the run's median CPU time per stream served or more (the same work
// ran slower: a host that slows the vCPU without stopping it, which the probe does not see).
// A burst may count under several; `bursts_unexplained` overlaps none.
// It is a reading aid, not proof: overlapping is not causing. write_trace_csv() writes every
// record, one per line, for a closer look.
//
// Control thread, after the run's threads are joined. Pure: no I/O but the stream given.
#include <cstdint>
#include <ostream>
#include <vector>

#include "runtime/engine/engine.h"
#include "runtime/engine/replay_feeder.h"
#include "runtime/rt/platform_stall_probe.h"

namespace jali::bench {

struct BenchTrace {
  std::int64_t origin_ns = 0;  // the run's start: times in the file are ms since it
  std::vector<engine::WorkerTrace> workers;
  std::vector<engine::FeederTick> ticks;
  std::uint64_t ticks_over = 0;  // ticks beyond the recorded ones
  std::vector<rt::PlatformStall> stalls;
  std::uint64_t stalls_over = 0;  // stalls the probe counted but did not keep
};

struct TraceSummary {
  std::uint64_t passes = 0;   // recorded, all workers
  std::uint64_t ticks = 0;
  std::uint64_t misses = 0;   // recorded (a worker keeps engine::Worker::kMissLog)
  std::uint64_t not_recorded = 0;  // passes, ticks, misses and stalls past their logs' capacity
  std::uint64_t bursts = 0;   // runs of one worker's misses less than kBurstGap apart
  std::uint64_t largest_burst = 0;  // misses
  // Bursts overlapping each (see above; not exclusive), and those overlapping none.
  std::uint64_t bursts_in_stall = 0;
  std::uint64_t bursts_worker_off_cpu = 0;
  std::uint64_t bursts_slow_feeder_tick = 0;
  std::uint64_t bursts_slow_services = 0;
  std::uint64_t bursts_unexplained = 0;
  std::int64_t longest_off_cpu_pass_ns = 0;  // the most wall time a pass was not charged, any worker
  std::int64_t longest_feeder_tick_ns = 0;
  double service_cpu_median_ns = 0.0;  // per pass: CPU time / streams served; the median
};

// Misses of one worker whose emissions are closer than this belong to one burst.
inline constexpr std::int64_t kBurstGapNs = 1'000'000;
// A pass whose services cost this many times the run's median is a slow one.
inline constexpr double kSlowServiceFactor = 2.0;

TraceSummary summarise_trace(const BenchTrace& trace, std::int64_t deadline_ns);

// CSV, header first: kind,who,begin_ms,end_ms,cpu_ms,count,helped. One line per pass
// (who = work0.., count = streams served), tick (who = feeder, count = blocks pushed), miss
// (who = the worker that emitted it; begin = audio arrival, end = emission) and stall (who =
// cpu0..; begin = when the probe should have woken, end = when it did). Times in ms since
// origin_ns, sorted by begin.
void write_trace_csv(const BenchTrace& trace, std::ostream& out);

}  // namespace jali::bench
