// `jali bench`: the CI smoke run (--seconds 2 --json: schema and sane numbers, no timing
// thresholds), --compare, --sweep-latency, bad input. The report's comparison:
// tests/bench/bench_report_test.cpp; its histogram: tests/rt/latency_histogram_test.cpp.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "runtime/rt/huge_page_heap.h"
#include "support/scoped_env.h"
#include "tools/cli_support.h"

using nlohmann::json;

namespace {

void check_percentiles(const json& j, const char* name, bool with_p90) {
  INFO(name);
  REQUIRE(j.contains(name));
  const json& p = j[name];
  for (const char* k : {"p50", "p99", "p999", "max"}) {
    REQUIRE(p.contains(k));
    REQUIRE(p[k].is_number());
    CHECK(p[k].get<double>() >= 0.0);
  }
  CHECK(p["p50"].get<double>() <= p["p99"].get<double>());
  CHECK(p["p99"].get<double>() <= p["p999"].get<double>());
  CHECK(p["p999"].get<double>() <= p["max"].get<double>());
  if (with_p90) {
    CHECK(p["p50"].get<double>() <= p["p90"].get<double>());
    CHECK(p["p90"].get<double>() <= p["p99"].get<double>());
  }
}

}  // namespace

TEST_CASE("bench: --seconds 2 --json gives one object with the documented schema and sane numbers",
          "[devices_and_ports]") {
  const auto r = jali::test::run_jali("bench --seconds 2 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j.is_object());
  CHECK(j["streams"] == 1);
  CHECK(j["workers"] == 1);
  // 2 s of audio at 60 fps is frames 0..120 (the frame at t = 2 s included once the input ends).
  const auto frames = j["frames"].get<std::uint64_t>();
  CHECK(frames >= 120);
  CHECK(frames <= 122);
  check_percentiles(j, "compute_us", true);
  check_percentiles(j, "latency_ms", false);
  check_percentiles(j, "receiver_latency_ms", false);
  CHECK(j["compute_us"]["p50"].get<double>() > 0.0);  // the pipeline does work per frame
  CHECK(j["compute_us"]["count"].get<std::uint64_t>() >= 5000);
  CHECK(j["latency_ms"]["count"] == frames);  // every frame was sent and timed
  // A frame cannot reach sendto before the worker produced it, nor the receiver before sendto.
  CHECK(j["latency_ms"]["max"].get<double>() >= j["engine_latency_ms"]["p50"].get<double>());
  CHECK(j["receiver_latency_ms"]["max"].get<double>() > 0.0);
  CHECK(j["datagrams_received"].get<std::uint64_t>() <= j["datagrams_sent"].get<std::uint64_t>());
  CHECK(j["datagrams_sent"].get<std::uint64_t>() >= frames);
  CHECK(j["deadline_misses"].is_number_unsigned());
  CHECK(j["drops"].is_number_unsigned());
  CHECK(j["realtime_factor"].get<double>() > 0.0);
  CHECK(j["cpu_realtime_factor"].get<double>() > 0.0);
  CHECK(j["peak_rss_mb"].get<double>() > 1.0);
  CHECK(j["memory_per_stream_kb"].get<double>() > 100.0);  // a stream's pipeline, ring and queues
  // jali runs itself again with glibc's heap in 2 MB pages (runtime/rt/huge_page_heap.h).
  CHECK(j["huge_page_heap"] == jali::rt::kHugePageHeapSupported);
  CHECK(j["audio_seconds"].get<double>() == Approx(2.0).margin(0.5));
  const json& s = j["settings"];
  CHECK(s["mode"] == "realtime");
  CHECK(s["rate"] == 48000);
  CHECK(s["fps"] == 60.0);
  CHECK(s["profile"] == "native");
  CHECK(s["seconds"] == 2.0);
  CHECK(s["rt_priority"] == 50);
  CHECK(s["feeder_tick_ms"] == 0.5);
  CHECK(s["steal_after_ms"] == 0.5);
  CHECK(s["cpu_latency_us"] == 0);
  CHECK(s["stagger"] == "block");
  // What the scheduler granted (SCHED_FIFO where permitted, else normal and why), and the CPU
  // latency QoS request held during the run (granted as root, else refused and why).
  CHECK(j["scheduling"].is_string());
  const std::string scheduling = j["scheduling"].get<std::string>();
  CHECK(!scheduling.empty());
  CHECK((scheduling.find("CPU latency QoS 0 us (idle CPUs poll)") != std::string::npos ||
         scheduling.find("CPU latency QoS 0 us not granted (") != std::string::npos));
  // And the kernel kept to it: while the request was held no CPU entered an idle state deeper
  // than polling (-1: this machine shows no cpuidle counters). cpuidle counts a halt when it
  // ends, so a CPU halted as the request came may add one on waking: at most one per CPU.
  REQUIRE(j["idle_halts"].is_number_integer());
  const auto halts = j["idle_halts"].get<std::int64_t>();
  CHECK(halts >= -1);
  if (scheduling.find("(idle CPUs poll)") != std::string::npos && halts >= 0)
    CHECK(halts <= static_cast<std::int64_t>(std::thread::hardware_concurrency()));
  // The platform measured alongside: stalls of a real-time probe, and how the misses split.
  const json& p = j["platform"];
  REQUIRE(p.is_object());
  CHECK(p["stalls"].is_number_unsigned());
  CHECK(p["max_late_ms"].get<double>() >= 0.0);
  const auto explained = p["explained_misses"].get<std::uint64_t>();
  CHECK(explained <= j["deadline_misses"].get<std::uint64_t>());
  CHECK(p["engine_misses"].get<std::uint64_t>() + explained == j["deadline_misses"].get<std::uint64_t>());
  // Where the worker's time went: servicing is part of its CPU time (both measured by the
  // worker itself). In real time a frame leaves with the block that released it, which woke the
  // worker: at least one wake-up per frame but for the look-ahead's frames (40 ms, 3 frames at
  // 60 fps), released together at the end of input. One stream: a pass serves it once at most.
  const json& w = j["worker_load"];
  REQUIRE(w.is_object());
  const double busy = w["busy_seconds"].get<double>();
  const double cpu = w["cpu_seconds"].get<double>();
  CHECK(busy > 0.0);
  CHECK(cpu > 0.0);
  CHECK(cpu < j["wall_seconds"].get<double>());
  CHECK(w["passes"].get<std::uint64_t>() + 3 >= frames);
  CHECK(w["services"].get<std::uint64_t>() + 3 >= frames);
  CHECK(w["services"].get<std::uint64_t>() <= w["passes"].get<std::uint64_t>() + 1);  // + the stop
  CHECK(w["cpu_ms_per_stream_second"].get<double>() == Approx(1e3 * cpu / j["audio_seconds"].get<double>()));
  // Work stealing: one stream on one worker has no peer to help or be helped by.
  CHECK(w["helped_services"] == 0);
  CHECK(w["deferred_services"] == 0);
}

TEST_CASE("bench: the table, --max with two streams, and --compare against a saved run", "[devices_and_ports]") {
  const jali::test::ScratchDir scratch("bench-compare");
  const auto& dir = scratch.path();
  const auto base = jali::test::run_jali("bench --seconds 1 --max --streams 2 --json");
  INFO(base.err);
  REQUIRE(base.exit_code == 0);
  const json b = json::parse(base.out);
  CHECK(b["streams"] == 2);
  CHECK(b["settings"]["mode"] == "max");
  CHECK(b["audio_seconds"].get<double>() >= 2.0 - 0.1);  // both streams played entirely
  {
    std::ofstream(dir / "base.json") << base.out;
  }
  const auto r = jali::test::run_jali("bench --seconds 1 --max --streams 2 --compare " + (dir / "base.json").string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("compute/frame (us)") != std::string::npos);
  CHECK(r.out.find("to sendto (ms)") != std::string::npos);
  CHECK(r.out.find("compute_us.p99") != std::string::npos);
  CHECK(r.out.find("realtime_factor") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("bench: --sweep-latency: at a look-ahead beyond the model horizon streaming equals offline") {
  const auto r = jali::test::run_jali("bench --seconds 2 --sweep-latency 0,40,3000 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json rows = json::parse(r.out)["sweep"];
  REQUIRE(rows.size() == 3);
  for (const auto& row : rows) {
    CHECK(row["frames"].get<std::uint64_t>() > 100);
    CHECK(row["mean_abs"].get<double>() <= row["max_abs"].get<double>());
    CHECK(row["added_latency_ms"].get<double>() >= row["latency_ms"].get<double>());
  }
  CHECK(rows[0]["provisional_frames"].get<std::uint64_t>() > 0);  // L = 0 must guess
  CHECK(rows[2]["provisional_frames"] == 0);
  CHECK(rows[2]["max_abs"].get<double>() == 0.0);
  CHECK(rows[0]["mean_abs"].get<double>() > rows[2]["mean_abs"].get<double>());
  const auto table = jali::test::run_jali("bench --seconds 2 --sweep-latency 0,80");
  REQUIRE(table.exit_code == 0);
  CHECK(table.out.find("look-ahead") != std::string::npos);
}

TEST_CASE("bench: --trace writes the run's passes, feeder ticks, misses and stalls as CSV and summarises them",
          "[devices_and_ports]") {
  const jali::test::ScratchDir scratch("bench-trace");
  const auto& dir = scratch.path();
  const std::string path = (dir / "trace.csv").string();
  const auto r = jali::test::run_jali("bench --streams 2 --workers 2 --seconds 2 --json --trace " + path);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j.contains("trace"));
  const json& t = j["trace"];
  CHECK(j["settings"]["trace"] == path);
  CHECK(t["not_recorded"] == 0);
  CHECK(t["passes"] == j["worker_load"]["passes"]);
  CHECK(t["feeder_ticks"].get<std::uint64_t>() > 0);
  CHECK(t["misses"] == j["deadline_misses"]);
  CHECK(t["bursts"].get<std::uint64_t>() <= t["misses"].get<std::uint64_t>());
  // A burst counts under every overlap it has, or as unexplained: never more of either than bursts.
  for (const char* k : {"bursts_in_stall", "bursts_worker_off_cpu", "bursts_slow_feeder_tick", "bursts_slow_services",
                        "bursts_unexplained"})
    CHECK(t[k].get<std::uint64_t>() <= t["bursts"].get<std::uint64_t>());
  CHECK(t["service_cpu_median_us"].get<double>() > 0.0);
  CHECK(t["longest_feeder_tick_ms"].get<double>() >= 0.0);
  std::ifstream in(path);
  std::string line;
  REQUIRE(std::getline(in, line));
  CHECK(line == "kind,who,begin_ms,end_ms,cpu_ms,count,helped");
  std::map<std::string, std::uint64_t> kinds;
  std::set<std::string> workers;
  while (std::getline(in, line)) {
    const std::string kind = line.substr(0, line.find(','));
    ++kinds[kind];
    if (kind == "pass") workers.insert(line.substr(5, line.find(',', 5) - 5));
  }
  CHECK(kinds["pass"] == t["passes"].get<std::uint64_t>());
  CHECK(kinds["tick"] == t["feeder_ticks"].get<std::uint64_t>());
  CHECK(kinds["miss"] == t["misses"].get<std::uint64_t>());
  CHECK(kinds["stall"] == std::min<std::uint64_t>(j["platform"]["stalls"].get<std::uint64_t>(), 4096 * j["settings"]["cores"].get<std::uint64_t>()));
  CHECK(workers == std::set<std::string>{"work0", "work1"});
  std::filesystem::remove_all(dir);
}

TEST_CASE("bench: --stagger frame and none are run, reported, and an unknown one refused", "[devices_and_ports]") {
  for (const std::string stagger : {"frame", "none"}) {
    INFO(stagger);
    const auto r = jali::test::run_jali("bench --streams 3 --seconds 1 --json --stagger " + stagger);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const json j = json::parse(r.out);
    CHECK(j["settings"]["stagger"] == stagger);
    CHECK(j["frames"].get<std::uint64_t>() > 0);
    CHECK(j["drops"] == 0);
  }
  const auto table = jali::test::run_jali("bench --streams 3 --seconds 1 --stagger frame");
  REQUIRE(table.exit_code == 0);
  CHECK(table.out.find("devices started over one frame period") != std::string::npos);
  const auto bad = jali::test::run_jali("bench --seconds 1 --stagger sideways");
  CHECK(bad.exit_code != 0);
  CHECK(bad.err.find("--stagger") != std::string::npos);
}

TEST_CASE("bench: bad input is refused with a message") {
  auto r = jali::test::run_jali("bench --sweep-latency 0,abc");
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("--sweep-latency") != std::string::npos);
  r = jali::test::run_jali("bench --compare /nonexistent/base.json --seconds 1");
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("/nonexistent/base.json") != std::string::npos);
  r = jali::test::run_jali("bench --profile nosuch --seconds 1");
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("nosuch") != std::string::npos);
  r = jali::test::run_jali("bench --max --realtime");
  CHECK(r.exit_code != 0);
  r = jali::test::run_jali("bench --cpu-latency -2 --seconds 1");
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("--cpu-latency") != std::string::npos);
  // A trace that cannot be written, and a trace of more than one run.
  for (const char* args : {"bench --seconds 1 --trace /nonexistent/dir/trace.csv",
                           "bench --find-capacity --trace /tmp/jali-trace-refused.csv",
                           "bench --sweep-latency 0,40 --trace /tmp/jali-trace-refused.csv"}) {
    INFO(args);
    r = jali::test::run_jali(args);
    CHECK(r.exit_code != 0);
    CHECK(r.err.find("--trace") != std::string::npos);
  }
}

TEST_CASE("bench: --cpu-latency -1 runs without a CPU latency request and says so", "[devices_and_ports]") {
  const auto r = jali::test::run_jali("bench --seconds 1 --cpu-latency -1 --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["settings"]["cpu_latency_us"] == -1);
  CHECK(j["scheduling"].get<std::string>().find("CPU latency QoS not requested") != std::string::npos);
  CHECK(j["idle_halts"].get<std::int64_t>() >= -1);  // idle CPUs may halt now: counted, not bounded
  CHECK(j["frames"].get<std::uint64_t>() > 0);
}

TEST_CASE("bench: --find-capacity with --capacity-trials runs every trial of a count and reports the search",
          "[devices_and_ports]") {
  // One or two streams: a count passes only if both of its trials pass. On a loaded machine a
  // trial may still fail (then the search reports what passed, or exits 1 if nothing did); what
  // must hold is the shape of the search and of the answer.
  const auto r = jali::test::run_jali("bench --find-capacity --streams 1 --capacity-limit 2 --seconds 1 --capacity-trials 2 --json");
  INFO(r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  // The first count is always tried twice unless its first trial fails.
  const bool first_ok = r.err.find("1 streams (trial 1 of 2): ok") != std::string::npos;
  CHECK((first_ok || r.err.find("1 streams (trial 1 of 2): FAIL") != std::string::npos));
  if (first_ok) CHECK(r.err.find("1 streams (trial 2 of 2): ") != std::string::npos);
  if (r.exit_code == 1) {
    CHECK(r.err.find("not even 1 stream(s)") != std::string::npos);
    return;
  }
  const json j = json::parse(r.out);
  const int capacity = j["capacity_streams"].get<int>();
  CHECK(capacity >= 1);
  CHECK(capacity <= 2);
  CHECK(j["streams"] == capacity);  // the figures are those of a passing run at that count
  CHECK(j["settings"]["capacity_trials"] == 2);
  CHECK(j["settings"]["mode"] == "realtime");
  // A count that passed ran both trials, and said so.
  CHECK(r.err.find(std::to_string(capacity) + " streams (trial 2 of 2): ok") != std::string::npos);
}

TEST_CASE("bench: --capacity-trials must be at least 1") {
  const auto r = jali::test::run_jali("bench --find-capacity --capacity-trials 0");
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("capacity-trials") != std::string::npos);
}

TEST_CASE("bench: GLIBC_TUNABLES=glibc.malloc.hugetlb=0 keeps the heap in 4 kB pages", "[devices_and_ports]") {
  const jali::test::ScopedEnv off("GLIBC_TUNABLES", "glibc.malloc.hugetlb=0");
  const auto r = jali::test::run_jali("bench --seconds 1 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(json::parse(r.out)["huge_page_heap"] == false);
}

TEST_CASE("bench: --hold-cpu holds the first CPU on schedule, pins the workers and says so", "[devices_and_ports]") {
  // 2 s at one hold every 100 ms: ~19 holds (the first comes 100 ms in). No timing verdicts
  // here; what it does to misses is measured in docs/bench.md.
  const auto r = jali::test::run_jali("bench --streams 4 --workers 2 --seconds 2 --hold-cpu 3 --hold-every 100 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["settings"]["hold_cpu_ms"] == 3.0);
  CHECK(j["settings"]["hold_every_ms"] == 100.0);
  CHECK(j["cpu_holds"].get<std::uint64_t>() >= 10);
  CHECK(j["cpu_holds"].get<std::uint64_t>() <= 40);
  const std::string scheduling = j["scheduling"].get<std::string>();
  CHECK(scheduling.find("workers pinned to CPUs") != std::string::npos);
  CHECK(scheduling.find("held by a SCHED_FIFO 99 thread") != std::string::npos);
  CHECK(j["frames"].get<std::uint64_t>() > 0);
  CHECK(j["drops"] == 0);
}

TEST_CASE("bench: --hold-cpu is refused with --max and when not shorter than its period") {
  for (const char* args : {"bench --hold-cpu 2 --max", "bench --hold-cpu 50 --hold-every 50"}) {
    INFO(args);
    const auto r = jali::test::run_jali(args);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("--hold-cpu") != std::string::npos);
  }
}
