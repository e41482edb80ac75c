#include "tools/bench/bench_run.h"
#include "runtime/rt/platform_stall_probe.h"

#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <thread>

#include "tools/bench/cpu_holder.h"
#include "tools/bench/loopback_receiver.h"
#include "tools/bench/send_timing.h"
#include "runtime/engine/engine.h"
#include "runtime/engine/replay_feeder.h"
#include "runtime/sinks/osc_publisher_sink.h"
#include "net/destinations.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/pipeline/offline_render.h"
#include "runtime/rt/cpu_affinity.h"
#include "runtime/rt/cpu_latency_request.h"
#include "runtime/rt/huge_page_heap.h"
#include "runtime/rt/idle_halts.h"
#include "runtime/rt/wall_clock.h"
#include "runtime/pipeline/voice_pipeline.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// The sanitizers' common allocator interface (<sanitizer/allocator_interface.h>, which GCC 12
// does not install; their runtimes export it).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#endif

namespace jali::bench {
namespace {

// Bytes the allocator has handed out and not taken back. Unlike the resident set it does not
// hide memory a later run reuses from an earlier one's frees. A sanitizer build has its own
// allocator, which glibc's mallinfo2 does not see.
double heap_in_use_kb() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return static_cast<double>(__sanitizer_get_current_allocated_bytes()) / 1024.0;
#else
  const struct mallinfo2 m = ::mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd) / 1024.0;
#endif
}

double cpu_seconds_now() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

double peak_rss_mb() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

PipelineConfig pipeline_config(const BenchSettings& s, const BenchMaterial& m, std::optional<double> latency) {
  PipelineConfig c;
  c.sample_rate = m.clip.sample_rate;
  c.fps = s.fps;
  c.latency = latency;
  c.stats = StatsMode::Running;
  return c;
}

// Release sample of each phoneme: its end + the aligner lag (what ReplayFeeder does).
std::vector<std::uint64_t> release_samples(const BenchMaterial& m, double lag_seconds) {
  std::vector<std::uint64_t> r;
  r.reserve(m.speech.phonemes.size());
  for (const auto& p : m.speech.phonemes)
    r.push_back(static_cast<std::uint64_t>(std::ceil((p.end.seconds + lag_seconds) * m.clip.sample_rate)));
  return r;
}

// --max: audio the feeder may queue per stream ahead of its worker (the ring holds 1 s).
constexpr double kMaxModeAheadSeconds = 0.5;

// --trace: passes per worker and feeder ticks kept at most (32 and 24 bytes each).
constexpr std::size_t kTraceCapacityLimit = 2'000'000;
// --max: the receiver reads its socket every millisecond, as a client on a timer would, instead
// of being woken for every batch the sink sends (thousands of wake-ups a second on the cores the
// workers need; its latency figure is not the point of --max).
constexpr std::chrono::microseconds kMaxModeReceiverPeriod{1000};

void validate(const BenchSettings& s) {
  if (s.streams < 1) throw InputError("--streams must be >= 1");
  if (s.capacity_trials < 1) throw InputError("--capacity-trials must be >= 1");
  if (s.workers < 1) throw InputError("--workers must be >= 1");
  if (!(s.seconds > 0.0)) throw InputError("--seconds must be > 0");
  if (!(s.latency_ms >= 0.0)) throw InputError("--latency must be >= 0");
  if (!(s.fps >= 1.0 && s.fps <= 1000.0)) throw InputError("--fps must be in 1..1000");
  if (s.rate < 8000 || s.rate > 192000) throw InputError("--rate must be in 8000..192000 Hz");
  if (s.block < 1) throw InputError("--block must be >= 1");
  if (!(s.hold_cpu_ms >= 0.0 && s.hold_every_ms > s.hold_cpu_ms && s.hold_every_ms <= 10000.0))
    throw InputError("--hold-cpu must be >= 0 ms and shorter than --hold-every (<= 10000 ms)");
  if (s.hold_cpu_ms > 0.0 && !s.realtime) throw InputError("--hold-cpu disturbs real-time runs; drop --max");
  if (!(s.steal_after_ms >= 0.0 && s.steal_after_ms <= 1000.0)) throw InputError("--steal-after must be in 0..1000 ms");
  if (!(s.feeder_tick_ms >= 0.0 && s.feeder_tick_ms <= 100.0)) throw InputError("--feeder-tick must be in 0..100 ms");
  if (s.realtime_priority < 0 || s.realtime_priority > 99) throw InputError("--rt-priority must be in 0..99");
  if (s.stagger != "block" && s.stagger != "frame" && s.stagger != "none")
    throw InputError("--stagger must be block, frame or none, not '" + s.stagger + "'");
  if (s.cpu_latency_us < -1 || s.cpu_latency_us > 100000) throw InputError("--cpu-latency must be in 0..100000 us, or -1 for no request");
}

BenchMaterial load(const BenchSettings& s) {
  std::string audio = s.audio, phonemes = s.phonemes;
  if (audio.empty()) {
    const std::string dir = corpus_dir();
    audio = dir + "/human_alsa_front_left.wav";
    if (phonemes.empty()) phonemes = dir + "/human_alsa_front_left.TextGrid";
  }
  if (phonemes.empty()) throw InputError("--audio needs --phonemes");
  return load_material(audio, phonemes, s.rate, s.seconds);
}

}  // namespace

Percentiles Percentiles::of(const rt::FineHistogram& h, double ns_per_unit) {
  Percentiles p;
  p.p50 = static_cast<double>(h.quantile(0.50)) / ns_per_unit;
  p.p90 = static_cast<double>(h.quantile(0.90)) / ns_per_unit;
  p.p99 = static_cast<double>(h.quantile(0.99)) / ns_per_unit;
  p.p999 = static_cast<double>(h.quantile(0.999)) / ns_per_unit;
  p.max = static_cast<double>(h.max()) / ns_per_unit;
  p.mean = h.mean() / ns_per_unit;
  p.count = h.count();
  return p;
}

rt::FineHistogram probe_compute(const BenchMaterial& m, const BenchSettings& s) {
  rt::FineHistogram h;
  const auto rate = static_cast<double>(m.clip.sample_rate);
  const double latency = s.latency_ms / 1000.0;
  const std::vector<std::uint64_t> release = release_samples(m, s.aligner_lag_ms / 1000.0);
  const std::uint64_t total = m.clip.samples.size();
  std::vector<Frame> out(64);
  // At least 5000 frames so that p99.9 rests on a few frames, not one.
  for (std::uint64_t before = 1; h.count() < 5000 && h.count() != before;) {
    before = h.count();
    VoicePipeline pipeline(pipeline_config(s, m, latency));
    std::uint64_t fed = 0, k = 0;
    std::size_t next = 0;
    std::int64_t carried = 0;
    while (fed < total) {
      const double t = static_cast<double>(k) / s.fps;
      std::uint64_t cut = static_cast<std::uint64_t>(std::ceil((t + latency) * rate));
      cut = std::max(cut, static_cast<std::uint64_t>(std::floor(t * rate)) + 1);
      cut = std::clamp<std::uint64_t>(cut, fed + 1, total);
      if (next < release.size() && release[next] > fed) cut = std::min(cut, release[next]);
      const std::int64_t t0 = rt::steady_now_ns();
      while (next < release.size() && release[next] <= fed) pipeline.push_phoneme(m.speech.phonemes[next++]);
      pipeline.push_audio(std::span<const float>(m.clip.samples).subspan(fed, cut - fed));
      const std::size_t n = pipeline.pull_frames(out);
      const std::int64_t t1 = rt::steady_now_ns();
      fed = cut;
      carried += t1 - t0;
      if (n > 0) {
        for (std::size_t i = 0; i < n; ++i) h.record(carried / static_cast<std::int64_t>(n));
        carried = 0;
        k += n;
      }
    }
  }
  return h;
}

BenchResult run_bench(const BenchSettings& s) {
  validate(s);
  // An unwritable trace fails now, not after the material is loaded and probed.
  if (!s.trace_path.empty() && !std::ofstream(s.trace_path)) throw InputError("--trace: cannot write " + s.trace_path);
  const BenchMaterial m = load(s);
  const rt::FineHistogram compute = probe_compute(m, s);
  return run_bench(s, m, compute);
}

BenchResult run_bench(const BenchSettings& s, const BenchMaterial& m, const rt::FineHistogram& compute) {
  validate(s);
  BenchResult r;
  r.settings = s;
  r.material = m.source;
  r.compute_us = Percentiles::of(compute, 1e3);

  // Room for every frame of the run (the material lasts `seconds`), and a margin.
  const auto expected_frames = static_cast<std::size_t>(s.streams * (s.seconds + 1.0) * s.fps) + 1024;
  LoopbackReceiver receiver(s.realtime ? std::chrono::microseconds{0} : kMaxModeReceiverPeriod, expected_frames);
  // The send path users ship (`jali stream --osc`, sink_options.cpp): destinations from the
  // options, an OscPublisherSink (sinks::FrameSender on the sink thread); the bench only observes.
  SendTiming timing(expected_frames);
  net::EncoderConfig common;
  common.fps = static_cast<float>(s.fps);
  common.latency_ms = static_cast<float>(s.latency_ms);
  sinks::SenderConfig osc;
  osc.destinations = net::destinations_from_options({receiver.endpoint().to_string()}, {s.profile}, {}, common);
  osc.observer = &timing;
  auto sink = std::make_unique<sinks::OscPublisherSink>(std::move(osc));
  const double heap_before = heap_in_use_kb();
  engine::EngineConfig ec;
  ec.workers = s.workers;
  // Real-time priority is for meeting deadlines; --max measures throughput, where preempting the
  // feeder at every block only adds context switches (measured: 880x -> 580-660x per core).
  ec.realtime_priority = s.realtime ? s.realtime_priority : 0;
  ec.steal_after_seconds = s.steal_after_ms / 1000.0;
  ec.pin_workers = s.hold_cpu_ms > 0.0;
  // A trace keeps the passes of a run of the expected length (up to 20 000 per worker-second:
  // real-time workers make a few thousand), up to a bound; later ones are counted.
  std::ofstream trace_file;
  if (!s.trace_path.empty()) {
    trace_file.open(s.trace_path);
    if (!trace_file) throw InputError("--trace: cannot write " + s.trace_path);
    ec.pass_trace_capacity = std::min<std::size_t>(kTraceCapacityLimit, static_cast<std::size_t>(s.seconds * 20000.0) + 10000);
  }
  engine::Engine engine(ec);
  std::vector<engine::ReplayStream> replay;
  const PhasedMaterial phases = phase_streams(m, s.streams, s.in_phase);
  for (int i = 0; i < s.streams; ++i) {
    engine::StreamConfig sc;
    sc.pipeline = pipeline_config(s, m, s.latency_ms / 1000.0);
    sc.deadline_seconds = s.deadline_ms / 1000.0;
    sc.min_block_frames = std::min<std::size_t>(s.block, 32);
    const auto id = engine.add_stream(sc);
    engine::ReplayStream rs;
    rs.input = &engine.input(id);
    rs.samples = phases.stream_samples(m, static_cast<std::size_t>(i));
    rs.phonemes = phases.phonemes[static_cast<std::size_t>(i)];
    rs.aligner_lag_seconds = s.aligner_lag_ms / 1000.0;
    replay.push_back(rs);
  }
  r.memory_per_stream_kb = std::max(0.0, heap_in_use_kb() - heap_before) / s.streams;
  r.huge_page_heap = rt::heap_uses_huge_pages();
  engine.add_sink(*sink);
  engine::ReplayConfig rc;
  rc.realtime = s.realtime;
  rc.block_frames = s.block;
  rc.tick_seconds = s.feeder_tick_ms / 1000.0;
  rc.stagger_seconds = s.stagger == "frame" ? 1.0 / s.fps : s.stagger == "none" ? 0.0 : -1.0;
  rc.realtime_priority = s.realtime_priority > 0 && s.realtime ? std::min(99, s.realtime_priority + 1) : 0;
  // --max measures throughput: let the feeder run up to half a second ahead of each stream's
  // worker, so one doorbell hands over ~94 blocks instead of ~4 and the figure is the
  // pipeline's cost, not a thread ping-pong per 20 ms (the 1 s ring holds it).
  if (!s.realtime) rc.max_ahead_seconds = kMaxModeAheadSeconds;
  if (!s.trace_path.empty()) {
    const double ticks_per_second =
        s.feeder_tick_ms > 0.0 ? 1000.0 / s.feeder_tick_ms : static_cast<double>(s.streams) * s.rate / static_cast<double>(s.block);
    rc.tick_trace_capacity = std::min<std::size_t>(kTraceCapacityLimit, static_cast<std::size_t>((s.seconds + 1.0) * ticks_per_second) + 1000);
  }
  engine::ReplayFeeder feeder(std::move(replay), rc);

  rt::StallProbeConfig pc;
  pc.stall_threshold_seconds = s.deadline_ms / 2000.0;
  pc.realtime_priority = s.realtime_priority > 0 ? 90 : 0;
  rt::PlatformStallProbe probe(pc);
  const rt::CpuLatencyRequest cpu_latency(s.realtime ? s.cpu_latency_us : -1);
  const std::int64_t halts0 = s.realtime ? rt::idle_halts_so_far() : -1;
  const double cpu0 = cpu_seconds_now();
  const std::int64_t origin_ns = rt::steady_now_ns();
  if (s.realtime) probe.start();
  engine.start();
  r.scheduling = engine.scheduling();
  std::unique_ptr<CpuHolder> holder;
  if (s.hold_cpu_ms > 0.0) {
    holder = std::make_unique<CpuHolder>(rt::usable_cpu(0), s.hold_cpu_ms / 1000.0, s.hold_every_ms / 1000.0);
    holder->start();
    r.scheduling += "; CPU " + std::to_string(holder->cpu()) + " held by a SCHED_FIFO 99 thread" +
                    (holder->refused().empty() ? "" : " (" + holder->refused() + ")");
  }
  feeder.start();
  if (rc.realtime_priority > 0) r.scheduling += ", " + feeder.scheduling() + " (replay feeder)";
  if (s.realtime) r.scheduling += "; " + cpu_latency.text();
  // Real time: the audio's length plus slack; --max: generous, a stuck run still ends.
  const auto budget = std::chrono::milliseconds(static_cast<long>(1000.0 * (s.realtime ? s.seconds + 30.0 : 600.0 + s.seconds * s.streams)));
  const bool finished = engine.wait_finished(budget);
  const std::int64_t end_ns = rt::steady_now_ns();
  if (halts0 >= 0) {
    const std::int64_t halts1 = rt::idle_halts_so_far();
    if (halts1 >= halts0) r.idle_halts = halts1 - halts0;
  }
  feeder.stop();
  engine.stop();
  if (holder) {
    holder->stop();
    r.cpu_holds = holder->holds();
  }
  probe.stop();
  receiver.stop();
  r.platform_stalls = probe.stall_count();
  r.platform_max_late_ms = static_cast<double>(probe.max_late_ns()) * 1e-6;
  const std::vector<rt::MissWindow> misses = engine.miss_windows();
  r.explained_misses = rt::explained_by_stalls(misses, probe.stalls());
  for (const engine::WorkerLoad& w : engine.worker_loads()) {
    r.worker_busy_seconds += static_cast<double>(w.busy_ns) * 1e-9;
    r.worker_cpu_seconds += static_cast<double>(w.cpu_ns) * 1e-9;
    r.worker_passes += w.passes;
    r.worker_services += w.services;
    r.helped_services += w.helped_services;
    r.deferred_services += w.deferred_services;
  }
  r.wall_seconds = static_cast<double>(end_ns - origin_ns) * 1e-9;
  r.cpu_seconds = cpu_seconds_now() - cpu0;
  if (!finished) std::fprintf(stderr, "jali bench: warning: the run did not finish in time; figures cover what ran\n");
  // Before the trace is copied and formatted: a traced run's peak is the run's, logs included.
  r.peak_rss_mb = peak_rss_mb();
  if (trace_file.is_open()) {
    BenchTrace trace;
    trace.origin_ns = origin_ns;
    trace.workers = engine.worker_traces();
    trace.ticks.assign(feeder.ticks().events().begin(), feeder.ticks().events().end());
    trace.ticks_over = feeder.ticks().over();
    trace.stalls = probe.stalls();
    trace.stalls_over = probe.stall_count() - probe.stalls().size();
    r.traced = true;
    r.trace = summarise_trace(trace, static_cast<std::int64_t>(std::llround(s.deadline_ms * 1e6)));
    write_trace_csv(trace, trace_file);
    trace_file.close();
    if (!trace_file) throw InputError("--trace: writing " + s.trace_path + " failed");
  }

  const engine::StreamStats total = engine.stats().total();
  r.frames = total.frames;
  r.deadline_misses = total.deadline_misses;
  const sinks::PublisherStats sent = sink->stats();
  r.datagrams_sent = sent.datagrams_sent;
  r.datagrams_received = receiver.datagrams();
  const std::uint64_t lost = r.datagrams_sent > r.datagrams_received ? r.datagrams_sent - r.datagrams_received : 0;
  r.drops = total.audio_blocks_dropped + total.phonemes_dropped + total.frames_dropped + sent.frames_dropped +
            sent.datagrams_dropped + sent.send_errors + lost;
  r.engine_latency_ms = Percentiles::of(timing.engine_latency(), 1e6);
  r.latency_ms = Percentiles::of(timing.send_latency(), 1e6);
  r.receiver_latency_ms = Percentiles::of(receiver.latency(timing.sent()), 1e6);
  r.audio_seconds = static_cast<double>(total.audio_frames) / m.clip.sample_rate;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const double used = std::min<double>(s.workers, cores);
  r.realtime_factor = r.wall_seconds > 0 ? r.audio_seconds / r.wall_seconds / used : 0.0;
  r.cpu_percent = r.wall_seconds > 0 ? 100.0 * r.cpu_seconds / r.wall_seconds : 0.0;
  r.cpu_realtime_factor = r.cpu_seconds > 0 ? r.audio_seconds / r.cpu_seconds : 0.0;
  return r;
}

CapacityResult find_capacity(const BenchSettings& base, int limit, void (*progress)(const char*)) {
  validate(base);
  if (!base.trace_path.empty()) throw InputError("--trace records one run: not with --find-capacity");
  BenchSettings s = base;
  s.realtime = true;
  const BenchMaterial m = load(s);
  const rt::FineHistogram compute = probe_compute(m, s);
  CapacityResult c;
  const int repeats = std::max(1, base.capacity_trials);
  auto run_once = [&](int n, int k, BenchResult& r) {
    s.streams = n;
    r = run_bench(s, m, compute);
    const std::uint64_t blamed = s.strict_misses ? r.deadline_misses : r.deadline_misses - r.explained_misses;
    const bool ok = blamed == 0 && r.drops == 0 && r.frames > 0;
    if (progress != nullptr) {
      char trial_of[64] = "";
      if (repeats > 1) std::snprintf(trial_of, sizeof trial_of, " (trial %d of %d)", k + 1, repeats);
      char line[400];
      std::snprintf(line, sizeof line,
                    "%d streams%s: %s (%llu misses, %llu of them in platform stalls; %llu drops, latency p99 %.3f ms, CPU %.0f %%)", n,
                    trial_of, ok ? "ok" : "FAIL", static_cast<unsigned long long>(r.deadline_misses),
                    static_cast<unsigned long long>(r.explained_misses), static_cast<unsigned long long>(r.drops),
                    r.latency_ms.p99, r.cpu_percent);
      progress(line);
    }
    return ok;
  };
  // A count passes when every one of its trials does; the first failure decides.
  auto trial = [&](int n) {
    BenchResult r;
    bool ok = true;
    for (int k = 0; k < repeats && ok; ++k) ok = run_once(n, k, r);
    c.trials.emplace_back(n, ok);
    if (ok && n > c.streams) {
      c.streams = n;
      c.at_capacity = std::move(r);
    }
    return ok;
  };
  // Doubling to bracket, then bisection.
  int good = 0, bad = limit + 1;
  for (int n = std::min(base.streams, limit); n <= limit; n = std::min(limit, n * 2)) {
    if (trial(n)) {
      good = n;
      if (n == limit) break;
    } else {
      bad = n;
      break;
    }
  }
  if (good == 0 && bad > 1) {  // the first trial failed: search below it
    good = 0;
  }
  while (bad - good > 1 && bad <= limit + 1) {
    const int mid = good + (bad - good) / 2;
    if (mid < 1) break;
    if (trial(mid)) good = mid;
    else bad = mid;
  }
  return c;
}

std::vector<SweepRow> sweep_latency(const BenchSettings& s, const std::vector<double>& latencies_ms) {
  if (!s.trace_path.empty()) throw InputError("--trace records one run: not with --sweep-latency");
  validate(s);
  const BenchMaterial m = load(s);
  RenderOptions ro;
  ro.fps = s.fps;
  ro.stats = StatsMode::Running;
  const RenderResult offline = render_aligned_speech(m.clip, m.speech, ro);
  ro.stats = StatsMode::Global;
  const RenderResult global = render_aligned_speech(m.clip, m.speech, ro);
  const std::vector<std::uint64_t> release = release_samples(m, s.aligner_lag_ms / 1000.0);
  std::vector<SweepRow> rows;
  for (double l : latencies_ms) {
    if (!(l >= 0.0)) throw InputError("--sweep-latency: look-aheads must be >= 0 ms");
    BenchSettings ls = s;
    ls.latency_ms = l;
    const rt::FineHistogram compute = probe_compute(m, ls);
    VoicePipeline p(pipeline_config(s, m, l / 1000.0));
    std::vector<Frame> frames;
    std::vector<Frame> buf(64);
    auto drain = [&] {
      for (std::size_t n; (n = p.pull_frames(buf)) > 0;) frames.insert(frames.end(), buf.begin(), buf.begin() + static_cast<long>(n));
    };
    const std::uint64_t total = m.clip.samples.size();
    std::uint64_t fed = 0;
    std::size_t next = 0;
    while (fed < total) {
      while (next < release.size() && release[next] <= fed) p.push_phoneme(m.speech.phonemes[next++]);
      std::uint64_t cut = std::min<std::uint64_t>(total, fed + s.block);
      if (next < release.size() && release[next] > fed) cut = std::min(cut, release[next]);
      p.push_audio(std::span<const float>(m.clip.samples).subspan(fed, cut - fed));
      fed = cut;
      drain();
    }
    while (next < release.size()) p.push_phoneme(m.speech.phonemes[next++]);
    p.finish();
    drain();
    SweepRow row;
    row.latency_ms = l;
    row.added_latency_ms = l + s.aligner_lag_ms + static_cast<double>(compute.quantile(0.99)) / 1e6;
    row.provisional_frames = p.counters().provisional_frames;
    const std::size_t n = std::min({frames.size(), offline.frames.size(), global.frames.size()});
    row.frames = n;
    double sum = 0.0, sum_g = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (int v = 0; v < kVisemeCount; ++v) {
        const auto vi = static_cast<std::size_t>(v);
        const double d = std::abs(static_cast<double>(frames[i].visemes[vi]) - offline.frames[i].visemes[vi]);
        sum += d;
        row.max_abs = std::max(row.max_abs, d);
        sum_g += std::abs(static_cast<double>(frames[i].visemes[vi]) - global.frames[i].visemes[vi]);
      }
    const double cells = static_cast<double>(n) * kVisemeCount;
    row.mean_abs = n ? sum / cells : 0.0;
    row.mean_abs_global = n ? sum_g / cells : 0.0;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace jali::bench
