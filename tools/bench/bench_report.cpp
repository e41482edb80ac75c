#include "tools/bench/bench_report.h"

#include <cstdio>
#include <thread>

#include "coarticulation/vocabulary/input_error.h"

namespace jali::bench {
namespace {

nlohmann::json pct(const Percentiles& p, bool with_p90) {
  nlohmann::json j{{"p50", p.p50}, {"p99", p.p99}, {"p999", p.p999}, {"max", p.max}, {"mean", p.mean}, {"count", p.count}};
  if (with_p90) j["p90"] = p.p90;
  return j;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0, double e = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d, e);
  return buf;
}

}  // namespace

nlohmann::json to_json(const BenchResult& r) {
  const BenchSettings& s = r.settings;
  nlohmann::json j;
  j["streams"] = s.streams;
  j["workers"] = s.workers;
  j["frames"] = r.frames;
  j["compute_us"] = pct(r.compute_us, true);
  j["engine_latency_ms"] = pct(r.engine_latency_ms, false);
  j["latency_ms"] = pct(r.latency_ms, false);
  j["receiver_latency_ms"] = pct(r.receiver_latency_ms, false);
  j["deadline_misses"] = r.deadline_misses;
  j["drops"] = r.drops;
  j["datagrams_sent"] = r.datagrams_sent;
  j["datagrams_received"] = r.datagrams_received;
  j["audio_seconds"] = r.audio_seconds;
  j["wall_seconds"] = r.wall_seconds;
  j["cpu_percent"] = r.cpu_percent;
  j["realtime_factor"] = r.realtime_factor;
  j["cpu_realtime_factor"] = r.cpu_realtime_factor;
  j["peak_rss_mb"] = r.peak_rss_mb;
  j["memory_per_stream_kb"] = r.memory_per_stream_kb;
  j["huge_page_heap"] = r.huge_page_heap;
  j["scheduling"] = r.scheduling;
  j["worker_load"] = {{"busy_seconds", r.worker_busy_seconds}, {"cpu_seconds", r.worker_cpu_seconds},
                      {"passes", r.worker_passes}, {"services", r.worker_services}, {"helped_services", r.helped_services},
                      {"deferred_services", r.deferred_services},
                      {"cpu_ms_per_stream_second", r.audio_seconds > 0 ? 1e3 * r.worker_cpu_seconds / r.audio_seconds : 0.0}};
  j["cpu_holds"] = r.cpu_holds;
  if (s.realtime) j["idle_halts"] = r.idle_halts;
  j["platform"] = {{"stalls", r.platform_stalls}, {"max_late_ms", r.platform_max_late_ms},
                   {"explained_misses", r.explained_misses},
                   {"engine_misses", r.deadline_misses - r.explained_misses}};
  j["settings"] = {{"seconds", s.seconds}, {"latency_ms", s.latency_ms}, {"fps", s.fps}, {"rate", s.rate},
                   {"profile", s.profile}, {"mode", s.realtime ? "realtime" : "max"},
                   {"deadline_ms", s.deadline_ms}, {"aligner_lag_ms", s.aligner_lag_ms},
                   {"block", s.block}, {"feeder_tick_ms", s.feeder_tick_ms}, {"steal_after_ms", s.steal_after_ms},
                   {"hold_cpu_ms", s.hold_cpu_ms}, {"hold_every_ms", s.hold_every_ms}, {"cpu_latency_us", s.cpu_latency_us},
                   {"rt_priority", s.realtime_priority}, {"in_phase", s.in_phase}, {"stagger", s.stagger}, {"capacity_trials", s.capacity_trials}, {"material", r.material},
                   {"cores", std::thread::hardware_concurrency()}};
  if (r.traced) {
    const TraceSummary& t = r.trace;
    j["settings"]["trace"] = s.trace_path;
    j["trace"] = {{"passes", t.passes}, {"feeder_ticks", t.ticks}, {"misses", t.misses},
                  {"not_recorded", t.not_recorded}, {"bursts", t.bursts}, {"largest_burst", t.largest_burst},
                  {"bursts_in_stall", t.bursts_in_stall}, {"bursts_worker_off_cpu", t.bursts_worker_off_cpu},
                  {"bursts_slow_feeder_tick", t.bursts_slow_feeder_tick},
                  {"bursts_slow_services", t.bursts_slow_services}, {"service_cpu_median_us", t.service_cpu_median_ns * 1e-3}, {"bursts_unexplained", t.bursts_unexplained},
                  {"longest_off_cpu_pass_ms", static_cast<double>(t.longest_off_cpu_pass_ns) * 1e-6},
                  {"longest_feeder_tick_ms", static_cast<double>(t.longest_feeder_tick_ns) * 1e-6}};
  }
  return j;
}

std::string format_table(const BenchResult& r) {
  const BenchSettings& s = r.settings;
  std::string o;
  o += "jali bench: " + std::to_string(s.streams) + " stream(s) on " + std::to_string(s.workers) + " worker(s), " +
       (s.realtime ? "real time" : "as fast as possible (--max)") + ", " + fmt("%.0f Hz, %.0f fps, L %.0f ms, D %.1f ms, ", s.rate, s.fps, s.latency_ms, s.deadline_ms) +
       "profile " + s.profile + "\n  material: " + r.material +
       (s.streams > 1 ? (s.in_phase ? ", every stream in step" : ", stream i plays it from i/N of an utterance in") : "") +
       (s.streams > 1 && s.realtime ? (s.stagger == "none"   ? "; one device: every block at the same instant"
                                      : s.stagger == "frame" ? "; devices started over one frame period"
                                                             : "; devices started over one block period")
                                    : "") +
       "\n  threads: " + r.scheduling + "\n";
  o += "                              p50       p90       p99     p99.9       max\n";
  const auto& c = r.compute_us;
  o += fmt("  compute/frame (us)    %9.2f %9.2f %9.2f %9.2f", c.p50, c.p90, c.p99, c.p999) + fmt(" %9.2f\n", c.max);
  auto row = [&](const char* name, const Percentiles& p) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %s %9.3f %9s %9.3f %9.3f %9.3f\n", name, p.p50, "-", p.p99, p.p999, p.max);
    o += buf;
  };
  row("engine emit (ms)    ", r.engine_latency_ms);
  row("to sendto (ms)      ", r.latency_ms);
  row("at receiver (ms)    ", r.receiver_latency_ms);
  o += "  (latencies: from audio arrival, beyond the look-ahead)\n";
  o += fmt("  frames %.0f, deadline misses %.0f, drops %.0f, datagrams sent %.0f / received %.0f\n", static_cast<double>(r.frames),
           static_cast<double>(r.deadline_misses), static_cast<double>(r.drops), static_cast<double>(r.datagrams_sent),
           static_cast<double>(r.datagrams_received));
  if (s.hold_cpu_ms > 0.0)
    o += fmt("  disturbance: the first CPU held %.1f ms every %.0f ms, %.0f times (--hold-cpu; its misses count as in a stall)\n",
             s.hold_cpu_ms, s.hold_every_ms, static_cast<double>(r.cpu_holds));
  if (s.realtime) {
    o += fmt("  platform: real-time probe held off the CPU up to %.3f ms, %.0f stall(s) > D/2; misses in a stall or its recovery %.0f, outside %.0f\n",
             r.platform_max_late_ms, static_cast<double>(r.platform_stalls), static_cast<double>(r.explained_misses),
             static_cast<double>(r.deadline_misses - r.explained_misses));
    if (r.idle_halts >= 0) o += fmt("  idle CPUs halted %.0f times during the run (cpuidle states deeper than polling)\n", static_cast<double>(r.idle_halts));
  }
  o += fmt("  audio %.1f s in %.2f s wall; CPU %.0f %% of a core; real-time factor %.1fx per core", r.audio_seconds,
           r.wall_seconds, r.cpu_percent, r.realtime_factor);
  o += s.realtime ? " (paced: not a throughput figure)\n"
                  : fmt("; %.1fx per CPU second (all threads)\n", r.cpu_realtime_factor);
  if (r.audio_seconds > 0)
    o += fmt("  workers: CPU %.3f ms per stream-second, %.0f %% of it servicing streams; %.0f wake-ups, "
             "%.1f services per stream-second;",
             1e3 * r.worker_cpu_seconds / r.audio_seconds,
             r.worker_cpu_seconds > 0 ? 100.0 * r.worker_busy_seconds / r.worker_cpu_seconds : 0.0,
             static_cast<double>(r.worker_passes), static_cast<double>(r.worker_services) / r.audio_seconds) +
         fmt(" %.0f services helped a held peer (%.0f put off)\n", static_cast<double>(r.helped_services),
             static_cast<double>(r.deferred_services));
  o += fmt("  peak RSS %.1f MB; %.1f kB allocated per stream; heap in ", r.peak_rss_mb, r.memory_per_stream_kb) +
       (r.huge_page_heap ? "2 MB pages\n" : "4 kB pages\n");
  if (r.traced) {
    const TraceSummary& t = r.trace;
    auto n = [](std::uint64_t v) { return static_cast<double>(v); };
    o += "  trace: " + s.trace_path + fmt(": %.0f passes, %.0f feeder ticks, %.0f misses kept (%.0f records past the logs' capacity)\n",
                                          n(t.passes), n(t.ticks), n(t.misses), n(t.not_recorded));
    o += fmt("    misses in %.0f burst(s), the largest %.0f; bursts overlapping a platform stall %.0f, a worker pass off its CPU >= D/4 %.0f,",
             n(t.bursts), n(t.largest_burst), n(t.bursts_in_stall), n(t.bursts_worker_off_cpu)) +
         fmt(" a feeder tick >= D/4 %.0f, services at >= 2x the median CPU %.0f, none of these %.0f\n", n(t.bursts_slow_feeder_tick),
             n(t.bursts_slow_services), n(t.bursts_unexplained));
    o += fmt("    longest time a pass was off its CPU %.3f ms; longest feeder tick %.3f ms; median CPU per service %.1f us\n",
             static_cast<double>(t.longest_off_cpu_pass_ns) * 1e-6, static_cast<double>(t.longest_feeder_tick_ns) * 1e-6,
             t.service_cpu_median_ns * 1e-3);
  }
  return o;
}

std::string format_sweep(const std::vector<SweepRow>& rows, const BenchSettings& s) {
  std::string o = fmt("jali bench --sweep-latency: %.0f Hz, %.0f fps, aligner lag %.0f ms; against the offline render\n", s.rate, s.fps, s.aligner_lag_ms);
  o += "  look-ahead   latency    mean|d|     max|d|   mean|d| vs global   provisional\n";
  o += "    (ms)     (ms, p99)  (running)  (running)      statistics          frames\n";
  for (const auto& r : rows)
    o += fmt("  %8.0f  %10.2f  %9.4f  %9.4f", r.latency_ms, r.added_latency_ms, r.mean_abs, r.max_abs) +
         fmt("          %9.4f  %12.0f\n", r.mean_abs_global, static_cast<double>(r.provisional_frames));
  return o;
}

nlohmann::json sweep_to_json(const std::vector<SweepRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows)
    a.push_back({{"latency_ms", r.latency_ms}, {"added_latency_ms", r.added_latency_ms}, {"mean_abs", r.mean_abs},
                 {"max_abs", r.max_abs}, {"mean_abs_global", r.mean_abs_global},
                 {"provisional_frames", r.provisional_frames}, {"frames", r.frames}});
  return a;
}

std::string format_compare(const nlohmann::json& cur, const nlohmann::json& base) {
  if (!base.is_object() || !base.contains("compute_us") || !base.contains("latency_ms"))
    throw InputError("--compare: the baseline is not a `jali bench --json` object");
  struct Item {
    const char* group;
    const char* key;
    bool higher_better;
  };
  static constexpr Item kItems[] = {
      {"compute_us", "p50", false}, {"compute_us", "p90", false}, {"compute_us", "p99", false},
      {"compute_us", "p999", false}, {"compute_us", "max", false}, {"latency_ms", "p50", false},
      {"latency_ms", "p99", false}, {"latency_ms", "p999", false}, {"latency_ms", "max", false},
      {"receiver_latency_ms", "p50", false}, {"receiver_latency_ms", "p99", false},
      {"receiver_latency_ms", "p999", false}, {"receiver_latency_ms", "max", false},
      {nullptr, "deadline_misses", false}, {nullptr, "drops", false}, {nullptr, "cpu_percent", false},
      {nullptr, "realtime_factor", true},
      {nullptr, "cpu_realtime_factor", true}, {nullptr, "peak_rss_mb", false}, {nullptr, "memory_per_stream_kb", false}};
  auto get = [](const nlohmann::json& j, const Item& it, double& v) {
    const nlohmann::json* p = &j;
    if (it.group != nullptr) {
      if (!p->contains(it.group)) return false;
      p = &(*p)[it.group];
    }
    if (!p->contains(it.key) || !(*p)[it.key].is_number()) return false;
    v = (*p)[it.key].get<double>();
    return true;
  };
  std::string o = "jali bench --compare: current / baseline (x < 1 is smaller)\n";
  for (const auto& key : {"streams", "workers"})
    if (cur.value(key, 0) != base.value(key, 0))
      o += std::string("  note: ") + key + " differ (" + std::to_string(cur.value(key, 0)) + " vs " +
           std::to_string(base.value(key, 0)) + " in the baseline)\n";
  // Settings that differ (a changed look-ahead, stagger or mode) make a ratio mean something else.
  if (cur.contains("settings") && base.contains("settings") && cur["settings"].is_object() && base["settings"].is_object())
    for (const auto& [key, value] : cur["settings"].items())
      if (key != "trace" && base["settings"].contains(key) && base["settings"][key] != value)
        o += "  note: settings." + key + " differ (" + value.dump() + " vs " + base["settings"][key].dump() + " in the baseline)\n";
  for (const Item& it : kItems) {
    const std::string name = it.group ? std::string(it.group) + "." + it.key : std::string(it.key);
    double a = 0, b = 0;
    if (!get(cur, it, a) || !get(base, it, b)) {
      o += "  " + name + std::string(name.size() < 28 ? 28 - name.size() : 1, ' ') + "missing\n";
      continue;
    }
    std::string verdict;
    if (a == b) verdict = "same";
    else verdict = ((a < b) != it.higher_better) ? "better" : "worse";
    std::string ratio = b != 0 ? fmt("x%.3f", a / b) : std::string(a == 0 ? "x1.000" : "(baseline 0)");
    o += "  " + name + std::string(name.size() < 28 ? 28 - name.size() : 1, ' ') + fmt("%12.4g -> %-12.4g ", b, a) + ratio + "  " + verdict + "\n";
  }
  return o;
}

}  // namespace jali::bench
