#include "runtime/engine/stream_stats.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>

namespace jali::engine {

StreamStats EngineStats::total() const {
  StreamStats t;
  double weighted = 0.0;
  bool all_finished = !streams.empty();
  bool all_muted = !streams.empty();
  for (const auto& s : streams) {
    t.frames += s.frames;
    t.deadline_misses += s.deadline_misses;
    t.frames_dropped += s.frames_dropped;
    t.audio_blocks += s.audio_blocks;
    t.audio_frames += s.audio_frames;
    t.audio_blocks_dropped += s.audio_blocks_dropped;
    t.audio_frames_dropped += s.audio_frames_dropped;
    t.gaps += s.gaps;
    t.gap_frames += s.gap_frames;
    t.overlap_frames += s.overlap_frames;
    t.phonemes_queued += s.phonemes_queued;
    t.phonemes_dropped += s.phonemes_dropped;
    t.phonemes_accepted += s.phonemes_accepted;
    t.phonemes_rejected += s.phonemes_rejected;
    t.phonemes_late += s.phonemes_late;
    t.nonfinite_samples += s.nonfinite_samples;
    t.pulses_dropped += s.pulses_dropped;
    t.controls_queued += s.controls_queued;
    t.controls_dropped += s.controls_dropped;
    t.controls_applied += s.controls_applied;
    t.controls_rejected += s.controls_rejected;
    t.latency_max_ns = std::max(t.latency_max_ns, s.latency_max_ns);
    t.latency_p50_ns = std::max(t.latency_p50_ns, s.latency_p50_ns);
    t.latency_p99_ns = std::max(t.latency_p99_ns, s.latency_p99_ns);
    t.deadline_seconds = std::max(t.deadline_seconds, s.deadline_seconds);
    weighted += s.latency_mean_ns * static_cast<double>(s.frames);
    all_finished = all_finished && s.finished;
    all_muted = all_muted && s.muted;
  }
  t.latency_mean_ns = t.frames > 0 ? weighted / static_cast<double>(t.frames) : 0.0;
  t.finished = all_finished;
  t.muted = all_muted;
  return t;
}

std::string format_stats_line(const StreamStats& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%" PRIu64 " frames, %" PRIu64 " deadline misses (D %.1f ms), latency mean %.3f ms "
                "p50 %.3f ms p99 %.3f ms max %.3f ms; dropped: audio %" PRIu64 " blocks (%" PRIu64
                " samples), phonemes %" PRIu64 ", frames %" PRIu64 "; gaps %" PRIu64 " (%" PRIu64
                " samples); phonemes %" PRIu64 " accepted, %" PRIu64 " rejected, %" PRIu64 " late",
                s.frames, s.deadline_misses, s.deadline_seconds * 1e3, s.latency_mean_ns * 1e-6,
                static_cast<double>(s.latency_p50_ns) * 1e-6, static_cast<double>(s.latency_p99_ns) * 1e-6,
                static_cast<double>(s.latency_max_ns) * 1e-6, s.audio_blocks_dropped,
                s.audio_frames_dropped, s.phonemes_dropped, s.frames_dropped, s.gaps, s.gap_frames,
                s.phonemes_accepted, s.phonemes_rejected, s.phonemes_late);
  std::string line = buf;
  // Late phonemes are the look-ahead's price, not a fault: say so where there are any.
  if (s.phonemes_late > 0) line += " (arrived after frames they shape were released; a longer look-ahead leaves fewer)";
  // Live controls only when a stream had any, so a stream without them prints what it always did.
  if (s.controls_applied > 0 || s.controls_rejected > 0 || s.controls_dropped > 0) {
    std::snprintf(buf, sizeof buf, "; controls %" PRIu64 " applied, %" PRIu64 " rejected, %" PRIu64 " dropped",
                  s.controls_applied, s.controls_rejected, s.controls_dropped);
    line += buf;
  }
  // NaN/Inf in the audio (a broken source or file) is analysed as silence: say so, it is never
  // expected from a sound card.
  if (s.nonfinite_samples > 0) line += "; " + std::to_string(s.nonfinite_samples) + " NaN/Inf samples analysed as silence";
  // Never expected (phonemes reach the pipeline as their audio does); frames near them are wrong.
  if (s.pulses_dropped > 0) line += "; " + std::to_string(s.pulses_dropped) + " curve pulses dropped (sampler full)";
  if (s.muted) line += "; muted";
  return line;
}

}  // namespace jali::engine
