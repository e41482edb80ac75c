#pragma once
// What the engine counts per stream, as a snapshot any thread can take (Engine::stats()), and
// the one-line report printed at exit, on SIGUSR1 and periodically.
#include <cstdint>
#include <string>
#include <vector>

namespace jali::engine {

struct StreamStats {
  std::uint32_t stream = 0;
  int worker = 0;
  int sample_rate = 0;
  double fps = 0.0;
  double latency_seconds = 0.0;   // L, look-ahead in force (live controls may have changed it)
  double deadline_seconds = 0.0;  // D
  bool finished = false;          // end of input seen and every frame emitted

  std::uint64_t frames = 0;            // frames emitted by the pipeline
  std::uint64_t deadline_misses = 0;   // frames with emit - audio arrival > D
  std::uint64_t frames_dropped = 0;    // frames a full sink queue refused (per sink)
  std::uint64_t audio_blocks = 0;      // audio blocks accepted into the ring
  std::uint64_t audio_frames = 0;      // samples accepted
  std::uint64_t audio_blocks_dropped = 0;  // ring full
  std::uint64_t audio_frames_dropped = 0;
  std::uint64_t gaps = 0;              // jumps in the sample index (device xruns, drops, loss)
  std::uint64_t gap_frames = 0;        // samples of media time skipped over, analysed as silence
  std::uint64_t overlap_frames = 0;    // repeated samples discarded (a source moving backwards)
  std::uint64_t phonemes_queued = 0;   // accepted by the ingest queue
  std::uint64_t phonemes_dropped = 0;  // ingest queue full
  std::uint64_t phonemes_accepted = 0; // by the pipeline
  std::uint64_t phonemes_rejected = 0; // by the pipeline (out of order, overlapping, invalid)
  std::uint64_t phonemes_late = 0;     // arrived after frames they would have shaped were out
  std::uint64_t nonfinite_samples = 0; // NaN/Inf audio samples, analysed as silence
  std::uint64_t pulses_dropped = 0;    // motion-curve pulses the frame sampler had no room for
  std::uint64_t controls_queued = 0;   // live controls accepted by the control queue
  std::uint64_t controls_dropped = 0;  // control queue full
  std::uint64_t controls_applied = 0;  // by the worker
  std::uint64_t controls_rejected = 0; // value out of range (nothing changed)
  bool muted = false;
  std::int64_t latency_max_ns = 0;     // emit - audio arrival
  double latency_mean_ns = 0.0;
  std::int64_t latency_p50_ns = 0;     // histogram bucket upper bounds (within 25 %)
  std::int64_t latency_p99_ns = 0;
};

struct EngineStats {
  std::vector<StreamStats> streams;
  // Sums of the counters, max of the maxima, frame-weighted mean latency; p50/p99 = the worst
  // stream's; finished and muted when every stream is.
  StreamStats total() const;
};

// "stream 0: 180 frames, 0 deadline misses (D 2.0 ms), latency mean 0.05 ms p99 0.12 ms max
// 0.31 ms; dropped: audio 0 blocks, phonemes 0, frames 0; gaps 0 (0 samples); phonemes 41
// accepted, 0 rejected, 0 late", then "; controls 5 applied, 0 rejected, 0 dropped" if any live
// control arrived, "; 12 NaN/Inf samples analysed as silence" if the audio had any, and
// "; muted" while muted.
std::string format_stats_line(const StreamStats& s);

}  // namespace jali::engine
