#pragma once
// `jali bench` as a library: one run of the real pipeline (replay -> audio ring -> engine
// workers -> OSC encode -> UDP sendto -> loopback receiver), the per-frame compute probe, the
// capacity search and the look-ahead sweep. Control thread only; each call starts and joins
// every thread it uses. Throws jali::InputError for bad settings or files.
#include <cstdint>
#include <string>
#include <vector>

#include "tools/bench/bench_material.h"
#include "tools/bench/bench_trace.h"
#include "runtime/rt/latency_histogram.h"

namespace jali::bench {

struct BenchSettings {
  int streams = 1;
  int workers = 1;
  double seconds = 10.0;      // audio played per stream
  double latency_ms = 40.0;   // look-ahead L
  double fps = 60.0;
  int rate = 48000;           // Hz; the bundled 48 kHz utterance is resampled for other rates
  std::string profile = "native";
  bool realtime = true;       // false: --max, as fast as the engine takes it
  double deadline_ms = 2.0;   // D
  double aligner_lag_ms = 0.0;
  std::size_t block = 256;    // samples per replayed audio block
  // Real time: the simulated devices are served on this tick (ReplayConfig::tick_seconds).
  double feeder_tick_ms = 0.5;
  // Real time: SCHED_FIFO priority of the engine's workers (sinks one below, feeder one above);
  // 0 = normal scheduling. --max runs at normal priority.
  int realtime_priority = 50;
  // Work stealing (EngineConfig::steal_after_seconds): a worker helps a peer whose streams have
  // waited this long; 0 = never (to measure what it gains).
  double steal_after_ms = 0.5;
  // Real time: a disturbance (bench::CpuHolder) holds the first CPU for hold_cpu_ms every
  // hold_every_ms, and the workers are pinned one per CPU, as when the host takes a vCPU away;
  // 0 = off. Misses during a hold count as in a platform stall (the probe is held too): compare
  // deadline_misses, or use strict_misses.
  double hold_cpu_ms = 0.0;
  double hold_every_ms = 200.0;
  // Real time: the CPU latency QoS asked for while a run lasts (rt::CpuLatencyRequest), µs;
  // 0 = idle CPUs poll instead of halting, as cyclictest asks by default; -1 = no request (the
  // machine as it idles).
  int cpu_latency_us = 0;
  // --find-capacity: a trial passes with zero drops and no deadline miss outside a platform
  // stall (the default: on a shared host the stalls are the neighbours'), or, strict, zero misses.
  bool strict_misses = false;
  // --find-capacity: a stream count passes only if each of this many trials passes (a figure
  // that held K times in a row is one to plan a show on; one burst fails a count).
  int capacity_trials = 1;
  // Every stream plays the material from the same instant (worst case: their load bursts
  // coincide). Default: stream i plays it from i / N of an utterance in (bench::phase_streams).
  bool in_phase = false;
  // Real time: how the simulated devices' start instants are spread (ReplayConfig::stagger_seconds).
  // "block" (default): over one block period: independent devices, but every stream's frames
  // fall due within two block periods of each other, the hardest case for the workers short of
  // one device. "frame": over one frame period (1/fps), as voices started at unrelated times.
  // "none": one device for all: every stream's blocks arrive at the same instant.
  std::string stagger = "block";
  // Non-empty: the run's passes, feeder ticks, misses and stalls are written there as CSV
  // (bench::write_trace_csv) and summarised in BenchResult::trace. One run only.
  std::string trace_path;
  std::string audio;          // empty: the bundled corpus utterance
  std::string phonemes;
};

// Percentiles of one histogram in its unit (µs or ms).
struct Percentiles {
  double p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
  std::uint64_t count = 0;
  static Percentiles of(const rt::FineHistogram& h, double ns_per_unit);
};

struct BenchResult {
  BenchSettings settings;
  std::string material;
  std::uint64_t frames = 0;
  Percentiles compute_us;           // per-frame compute (probe), µs
  Percentiles engine_latency_ms;    // audio arrival -> frame emitted by the worker
  Percentiles latency_ms;           // audio arrival -> sendto returned
  Percentiles receiver_latency_ms;  // audio arrival -> datagram received on loopback
  std::uint64_t deadline_misses = 0;
  std::uint64_t drops = 0;          // audio blocks + phonemes + frames (sink queue) + datagrams
  std::uint64_t datagrams_sent = 0;
  std::uint64_t datagrams_received = 0;
  double audio_seconds = 0.0;       // all streams
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;         // process user + system during the run
  double cpu_percent = 0.0;         // of one core
  double realtime_factor = 0.0;     // audio s per wall s per core used (min(workers, cores))
  // Audio s per CPU s of the whole process (every thread: feeder, workers, sink, receiver).
  // On a shared machine the wall figure also measures the other tenants; this one does not.
  double cpu_realtime_factor = 0.0;
  double peak_rss_mb = 0.0;
  double memory_per_stream_kb = 0.0;  // heap allocated building the streams, per stream
  bool huge_page_heap = false;        // the heap asks for 2 MB pages (rt::heap_uses_huge_pages)
  std::string scheduling;           // Engine::scheduling(): what the priority request got
  // The platform, measured alongside in real time (rt::PlatformStallProbe, FIFO 90, per CPU):
  // wake-ups of a real-time probe later than D / 2, and the misses that overlap one of them or
  // its recovery. deadline_misses - explained_misses is what the engine itself is to blame for.
  std::uint64_t platform_stalls = 0;
  double platform_max_late_ms = 0.0;
  std::uint64_t explained_misses = 0;
  // The workers together (Engine::worker_loads): time servicing streams, their CPU time, wakes.
  double worker_busy_seconds = 0.0;
  double worker_cpu_seconds = 0.0;
  std::uint64_t worker_passes = 0;
  std::uint64_t worker_services = 0;    // streams served (about one per frame, plus phonemes)
  std::uint64_t helped_services = 0;    // services of a peer's streams (work stealing)
  std::uint64_t deferred_services = 0;  // services put off while the stream was on a peer
  std::uint64_t cpu_holds = 0;          // --hold-cpu: holds made during the run
  // Real time: entries of the CPUs into idle states deeper than polling during the run
  // (rt::idle_halts_so_far); 0 while a 0 µs --cpu-latency request is held (but for a halt
  // under way as it came, counted when it ends); -1: not known.
  std::int64_t idle_halts = -1;
  // settings.trace_path given: what the trace shows (summarise_trace).
  bool traced = false;
  TraceSummary trace;
};

// The per-frame compute probe: one VoicePipeline on this thread, fed exactly up to each frame's
// release point, timing push + pull per frame (steady_clock, ~20 ns overhead).
rt::FineHistogram probe_compute(const BenchMaterial& m, const BenchSettings& s);

// One run. Loads the material (or takes it) and fills everything above.
BenchResult run_bench(const BenchSettings& s);
BenchResult run_bench(const BenchSettings& s, const BenchMaterial& m, const rt::FineHistogram& compute);

// The largest stream count in [1, limit] whose real-time run has zero drops and no deadline miss
// outside a platform stall (strict_misses: zero misses); `progress` (may be null) gets one line
// per trial.
struct CapacityResult {
  int streams = 0;
  BenchResult at_capacity;
  std::vector<std::pair<int, bool>> trials;  // (streams, passed)
};
CapacityResult find_capacity(const BenchSettings& s, int limit, void (*progress)(const char*));

// Fidelity of streaming at each look-ahead against the offline render of the same material.
struct SweepRow {
  double latency_ms = 0.0;         // L
  double added_latency_ms = 0.0;   // L + aligner lag + per-frame compute p99
  double mean_abs = 0.0;           // mean |Δ| of the viseme weights vs offline (running stats)
  double max_abs = 0.0;
  double mean_abs_global = 0.0;    // vs the offline render with global statistics (§4.3)
  std::uint64_t provisional_frames = 0;
  std::uint64_t frames = 0;
};
std::vector<SweepRow> sweep_latency(const BenchSettings& s, const std::vector<double>& latencies_ms);

}  // namespace jali::bench
