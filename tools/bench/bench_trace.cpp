#include "tools/bench/bench_trace.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <string>

namespace jali::bench {

namespace {

struct Window {
  std::int64_t begin_ns, end_ns;
};

// True if some worker's pass overlapping `w` satisfies `test`. One worker's passes follow each
// other, so they are sorted by end as well as by begin: the search starts at the first to end
// within the window.
template <class Test>
bool any_pass_over(const BenchTrace& t, const Window& w, Test test) noexcept {
  for (const engine::WorkerTrace& worker : t.workers) {
    auto it = std::lower_bound(worker.passes.begin(), worker.passes.end(), w.begin_ns,
                               [](const engine::PassRecord& p, std::int64_t x) { return p.end_ns < x; });
    for (; it != worker.passes.end() && it->begin_ns <= w.end_ns; ++it)
      if (test(*it)) return true;
  }
  return false;
}

// A feeder tick overlapping `w`, at least `min_length` long (ticks follow each other too).
bool slow_tick_over(const BenchTrace& t, const Window& w, std::int64_t min_length) noexcept {
  auto it = std::lower_bound(t.ticks.begin(), t.ticks.end(), w.begin_ns,
                             [](const engine::FeederTick& k, std::int64_t x) { return k.end_ns < x; });
  for (; it != t.ticks.end() && it->begin_ns <= w.end_ns; ++it)
    if (it->end_ns - it->begin_ns >= min_length) return true;
  return false;
}

}  // namespace

TraceSummary summarise_trace(const BenchTrace& t, std::int64_t deadline_ns) {
  TraceSummary s;
  s.ticks = t.ticks.size();
  s.not_recorded = t.ticks_over + t.stalls_over;
  for (const engine::FeederTick& k : t.ticks) s.longest_feeder_tick_ns = std::max(s.longest_feeder_tick_ns, k.end_ns - k.begin_ns);
  const std::int64_t quarter = deadline_ns / 4;
  std::vector<double> per_service;  // CPU ns per stream served, each pass that served any
  for (const engine::WorkerTrace& w : t.workers)
    for (const engine::PassRecord& p : w.passes)
      if (p.services > 0) per_service.push_back(static_cast<double>(p.cpu_ns) / p.services);
  if (!per_service.empty()) {
    auto middle = per_service.begin() + static_cast<std::ptrdiff_t>(per_service.size() / 2);
    std::nth_element(per_service.begin(), middle, per_service.end());
    s.service_cpu_median_ns = *middle;
  }
  const double slow_service = kSlowServiceFactor * s.service_cpu_median_ns;
  for (const engine::WorkerTrace& w : t.workers) {
    s.passes += w.passes.size();
    s.misses += w.misses.size();
    s.not_recorded += w.passes_over + w.misses_over;
    for (const engine::PassRecord& p : w.passes)
      s.longest_off_cpu_pass_ns = std::max(s.longest_off_cpu_pass_ns, p.end_ns - p.begin_ns - p.cpu_ns);

    std::vector<rt::MissWindow> misses = w.misses;
    std::sort(misses.begin(), misses.end(),
              [](const rt::MissWindow& a, const rt::MissWindow& b) { return a.emit_ns < b.emit_ns; });
    for (std::size_t i = 0; i < misses.size();) {
      std::size_t j = i + 1;
      Window window{misses[i].arrival_ns, misses[i].emit_ns};
      while (j < misses.size() && misses[j].emit_ns - misses[j - 1].emit_ns < kBurstGapNs) {
        window.begin_ns = std::min(window.begin_ns, misses[j].arrival_ns);
        window.end_ns = std::max(window.end_ns, misses[j].emit_ns);
        ++j;
      }
      ++s.bursts;
      s.largest_burst = std::max<std::uint64_t>(s.largest_burst, j - i);
      const rt::MissWindow whole{window.begin_ns, window.end_ns};
      const bool stall = rt::explained_by_stalls(std::span<const rt::MissWindow>(&whole, 1), t.stalls) > 0;
      // A pass off its CPU (wall time not charged to it) for a quarter of the deadline or more.
      const bool off_cpu =
          any_pass_over(t, window, [&](const engine::PassRecord& p) { return p.end_ns - p.begin_ns - p.cpu_ns >= quarter; });
      // A slow tick up to a deadline before the arrivals counts too: the blocks it pushed late
      // (stamped when pushed) come due together, and the next tick's stamp starts the window.
      const bool slow_tick = slow_tick_over(t, Window{window.begin_ns - deadline_ns, window.end_ns}, quarter);
      // A pass that ran a quarter of the deadline on its CPU at kSlowServiceFactor x the median
      // per stream served or more.
      const bool slow = s.service_cpu_median_ns > 0.0 && any_pass_over(t, window, [&](const engine::PassRecord& p) {
                          return p.services > 0 && p.cpu_ns >= quarter &&
                                 static_cast<double>(p.cpu_ns) / p.services >= slow_service;
                        });
      s.bursts_in_stall += stall;
      s.bursts_worker_off_cpu += off_cpu;
      s.bursts_slow_feeder_tick += slow_tick;
      s.bursts_slow_services += slow;
      s.bursts_unexplained += !(stall || off_cpu || slow_tick || slow);
      i = j;
    }
  }
  return s;
}

void write_trace_csv(const BenchTrace& t, std::ostream& out) {
  struct Line {
    std::int64_t begin_ns, end_ns, cpu_ns;  // cpu_ns < 0: not a pass
    const char* kind;
    std::string who;
    std::uint64_t count, helped;
  };
  std::vector<Line> lines;
  for (std::size_t w = 0; w < t.workers.size(); ++w) {
    const std::string who = "work" + std::to_string(w);
    for (const engine::PassRecord& p : t.workers[w].passes)
      lines.push_back({p.begin_ns, p.end_ns, p.cpu_ns, "pass", who, p.services, p.helped});
    for (const rt::MissWindow& m : t.workers[w].misses) lines.push_back({m.arrival_ns, m.emit_ns, -1, "miss", who, 1, 0});
  }
  for (const engine::FeederTick& k : t.ticks) lines.push_back({k.begin_ns, k.end_ns, -1, "tick", "feeder", k.blocks, 0});
  for (const rt::PlatformStall& s : t.stalls)
    lines.push_back({s.expected_ns, s.woke_ns, -1, "stall", "cpu" + std::to_string(s.cpu), 1, 0});
  std::stable_sort(lines.begin(), lines.end(), [](const Line& a, const Line& b) { return a.begin_ns < b.begin_ns; });

  auto ms = [&t](std::int64_t ns) { return static_cast<double>(ns - t.origin_ns) * 1e-6; };
  out << "kind,who,begin_ms,end_ms,cpu_ms,count,helped\n";
  char buffer[160];
  for (const Line& l : lines) {
    char cpu[32] = "";
    if (l.cpu_ns >= 0) std::snprintf(cpu, sizeof cpu, "%.3f", static_cast<double>(l.cpu_ns) * 1e-6);
    std::snprintf(buffer, sizeof buffer, "%s,%s,%.3f,%.3f,%s,%" PRIu64 ",%" PRIu64 "\n", l.kind, l.who.c_str(),
                  ms(l.begin_ns), ms(l.end_ns), cpu, l.count, l.helped);
    out << buffer;
  }
}

}  // namespace jali::bench
