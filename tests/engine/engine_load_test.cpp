// Under load. The quick suite runs short versions ([engine][load]); the full acceptance runs
// are hidden ([.load]) and run with:
//   build/<dir>/tests/engine_tests "[.load]" -s      (about 75 s; docs/engine.md)
// 1 stream of 10 min audio as fast as possible; 64 streams on 2 workers for 60 s of real-time
// replay: zero deadline misses, zero drops, RSS growth < 1 %, figures printed.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <thread>
#include <unistd.h>

#include "support/engine_test_support.h"
#include "runtime/rt/platform_stall_probe.h"

using namespace jali;
using namespace jali::test;

namespace {

long rss_kib() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

struct LoadResult {
  engine::StreamStats total;
  double wall = 0.0;
  double media = 0.0;
  long rss_warm = 0;
  long rss_end = 0;
  std::uint64_t invalid = 0;
  std::uint64_t breaks = 0;
  std::string scheduling;
  // The platform, measured alongside: stalls of a real-time probe thread.
  std::uint64_t stalls = 0;
  double stall_max_ms = 0.0;
  std::uint64_t explained_misses = 0;  // misses whose window overlaps a stall
};

// `streams` replicas of `u` on `workers` workers; RSS sampled once `warm_fraction` of the frames
// are out, and again at the end (before stop).
LoadResult run_load(const Utterance& u, int streams, int workers, bool realtime, double warm_fraction) {
  engine::EngineConfig ec;
  ec.workers = workers;
  // Real time is the live case: workers at SCHED_FIFO, as `jali live` and `jali bench` run them
  // (where refused, the run is at normal priority and the printed figures say so).
  ec.realtime_priority = realtime ? 50 : 0;
  // Sinks first: the engine's destructor drains into them.
  sinks::MemorySink sink(false);
  engine::Engine e(ec);
  std::vector<engine::ReplayStream> replay;
  for (int i = 0; i < streams; ++i) {
    engine::StreamConfig sc;
    sc.pipeline.sample_rate = u.clip.sample_rate;
    sc.pipeline.latency = 0.04;
    const auto id = e.add_stream(sc);
    replay.push_back(aligned_replay(e.input(id), u));
  }
  e.add_sink(sink);
  engine::ReplayConfig rc;
  rc.realtime = realtime;
  engine::ReplayFeeder feeder(std::move(replay), rc);
  rc.realtime_priority = realtime ? 51 : 0;  // the simulated devices' audio threads
  const double expected_frames = streams * u.clip.duration_seconds() * 60.0;
  rt::StallProbeConfig pc;
  pc.stall_threshold_seconds = 0.001;  // D / 2
  pc.realtime_priority = 90;  // above every thread of ours: its lateness is the platform's alone
  rt::PlatformStallProbe probe(pc);
  LoadResult r;
  const auto t0 = std::chrono::steady_clock::now();
  probe.start();
  e.start();
  feeder.start();
  while (static_cast<double>(e.stats().total().frames) < warm_fraction * expected_frames && !feeder.done())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  r.rss_warm = rss_kib();
  r.scheduling = e.scheduling();
  feeder.join();
  REQUIRE(e.wait_finished(std::chrono::seconds(600)));
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rss_end = rss_kib();
  e.stop();
  probe.stop();
  r.stalls = probe.stall_count();
  r.stall_max_ms = static_cast<double>(probe.max_late_ns()) * 1e-6;
  const std::vector<rt::MissWindow> misses = e.miss_windows();
  r.explained_misses = rt::explained_by_stalls(misses, probe.stalls());
  r.total = e.stats().total();
  r.media = streams * u.clip.duration_seconds();
  for (const auto& [s, c] : sink.checks()) {
    r.invalid += c.invalid_values;
    r.breaks += c.index_breaks;
  }
  return r;
}

void print(const char* what, const LoadResult& r) {
  std::printf("\n%s: %.1f s of audio in %.2f s wall (%.1fx real time); %llu frames, %llu deadline misses, "
              "latency mean %.3f ms p99 %.3f ms max %.3f ms; drops: audio %llu, phonemes %llu, frames %llu; "
              "RSS %ld -> %ld KiB (%+.2f %%); threads: %s\n",
              what, r.media, r.wall, r.media / r.wall, static_cast<unsigned long long>(r.total.frames),
              static_cast<unsigned long long>(r.total.deadline_misses), r.total.latency_mean_ns * 1e-6,
              r.total.latency_p99_ns * 1e-6, r.total.latency_max_ns * 1e-6,
              static_cast<unsigned long long>(r.total.audio_blocks_dropped),
              static_cast<unsigned long long>(r.total.phonemes_dropped),
              static_cast<unsigned long long>(r.total.frames_dropped), r.rss_warm, r.rss_end,
              100.0 * static_cast<double>(r.rss_end - r.rss_warm) / static_cast<double>(r.rss_warm),
              r.scheduling.c_str());
  if (r.stalls > 0 || r.stall_max_ms > 0.0)
    std::printf("  platform: a real-time probe thread per CPU was held off the CPU up to %.3f ms, %llu stall(s) > 1 ms; "
                "%llu of the %llu deadline misses overlap a stall, %llu do not\n",
                r.stall_max_ms, static_cast<unsigned long long>(r.stalls),
                static_cast<unsigned long long>(r.explained_misses),
                static_cast<unsigned long long>(r.total.deadline_misses),
                static_cast<unsigned long long>(r.total.deadline_misses - r.explained_misses));
}

// `strict`: the acceptance figures (zero deadline misses, RSS growth < 1 %), meant for a machine
// that is not also running other jobs. The quick versions check everything else and print the
// misses: on a shared, overloaded CI box a 2 ms deadline measures the neighbours.
// Real time, the misses are also read against the platform (rt::PlatformStallProbe: moments when
// the machine itself ran no real-time thread for longer than D / 2) and printed: how many fall in
// such a stall or its recovery, how many the engine is to blame for. The check stays the raw
// count: the acceptance asks for zero misses, and a host that stalls cannot give that.
void require_clean(const LoadResult& r, bool strict) {
  CHECK(r.total.finished);
  CHECK(r.total.deadline_misses <= r.total.frames);
  if (strict) CHECK(r.total.deadline_misses == 0);
  CHECK(r.total.audio_blocks_dropped == 0);
  CHECK(r.total.phonemes_dropped == 0);
  CHECK(r.total.frames_dropped == 0);
  CHECK(r.invalid == 0);
  CHECK(r.breaks == 0);
  if (strict) CHECK(static_cast<double>(r.rss_end - r.rss_warm) < 0.01 * static_cast<double>(r.rss_warm));
}

}  // namespace

TEST_CASE("load, short: one 60 s stream as fast as possible", "[engine][load]") {
  const Utterance u = repeat_utterance(load_utterance("human_librivox_0880"), 20);
  const LoadResult r = run_load(u, 1, 1, false, 0.2);
  print("1 stream x 60 s, as fast as possible", r);
  require_clean(r, false);
  CHECK(r.media / r.wall > 1.0);
}

TEST_CASE("load, short: 16 streams on 2 workers, 3 s real-time replay", "[engine][load]") {
  const Utterance u = load_utterance("festival_slt_question");
  const LoadResult r = run_load(u, 16, 2, true, 0.3);
  print("16 streams x 3.1 s real time on 2 workers", r);
  require_clean(r, false);
}

TEST_CASE("load: one 10-minute stream as fast as possible", "[.load]") {
  const Utterance base = load_utterance("human_librivox_0880");
  const int copies = static_cast<int>(std::ceil(600.0 / base.clip.duration_seconds()));
  const Utterance u = repeat_utterance(base, copies);
  const LoadResult r = run_load(u, 1, 1, false, 0.1);
  print("1 stream x 10 min, as fast as possible", r);
  require_clean(r, true);
}

TEST_CASE("load: 64 streams on 2 workers, 60 s real-time replay", "[.load]") {
  const Utterance base = load_utterance("festival_slt_question");
  const int copies = static_cast<int>(std::ceil(60.0 / base.clip.duration_seconds()));
  const Utterance u = repeat_utterance(base, copies);
  const LoadResult r = run_load(u, 64, 2, true, 0.1);
  print("64 streams x 60 s real time on 2 workers", r);
  require_clean(r, true);
}
