#pragma once
// VoicePipeline: everything one voice (stream) computes, single-threaded and incremental.
// Audio blocks and phoneme events go in, finished Frames come out. The offline render
// (`jali render`) feeds it a whole file and drains it at the end; the streaming engine feeds it
// block by block from a worker thread. Both are the same code, so with a look-ahead of at
// least horizon() the streamed frames equal the rendered ones.
//
// Thread: owned by exactly one thread at a time (an engine worker). After construction no
// method allocates, locks or blocks (real-time safe); construction allocates everything.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "analysis/jali_estimator.h"
#include "coarticulation/vocabulary/frame.h"
#include "coarticulation/model_params.h"
#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/viseme_table.h"

namespace jali {

struct PipelineConfig {
  int sample_rate = 48000;         // Hz of the audio pushed
  double fps = 60.0;               // output frame rate
  // Look-ahead L (seconds): frame k is released once audio up to t_k + L has been pushed.
  // std::nullopt = offline: release a frame only when nothing later can change it.
  std::optional<double> latency;
  // JA/LI: audio-driven (`audio_driven_jali`) with running statistics — what streaming can
  // do — or, offline, from keys the caller computed beforehand with global statistics (§4.3):
  // stats = Global and fixed_keys set. Not audio-driven: constant ja_default / li_default.
  StatsMode stats = StatsMode::Running;
  std::span<const JaliKey> fixed_keys;  // stats == Global: in time order; must outlive the pipeline
  std::optional<float> ja_override;     // animator overrides win over any source (from frame 0;
  std::optional<float> li_override;     // live changes: set_ja_override / set_li_override)
  bool audio_driven_jali = true;  // false: JA/LI constant (the defaults below, or the overrides)
  float ja_default = 0.333f;      // paper Fig. 4
  float li_default = 0.5f;
  // A JA/LI key takes effect as a smooth ramp from the held value, starting at the key (the
  // candidate phoneme's start) and lasting this long: the jaw moves like an articulation.
  double jali_ramp = 0.120;
  JaliEstimatorConfig estimator;  // Running: statistics prior, forgetting, ...
  ModelParams model;              // co-articulation parameters (defaults: paper, Appendix A.1)
  const VisemeTable* visemes = nullptr;  // nullptr = the shipped table; must outlive the pipeline
  // Output continuity: no channel moves faster than this (weight per second). Inactive on curves
  // built from on-time input (their steepest ramps are ~25/s); it turns the jump a late phoneme
  // would cause into a shortened onset.
  double max_slew_per_second = 40.0;
  // Streaming: a frame released before it is final shows every phoneme known so far, as if
  // the input ended there (StreamingCoarticulator's preview). false: only articulations whose
  // context is complete (a vowel waiting for its next-but-one phoneme shows nothing).
  bool preview_provisional = true;
  std::uint32_t stream_id = 0;
  std::size_t max_pending_phonemes = 512;
};

struct PipelineCounters {
  std::uint64_t frames = 0;
  std::uint64_t phonemes_accepted = 0;
  std::uint64_t phonemes_rejected = 0;   // out of order, overlapping, invalid (by the solver)
  std::uint64_t phonemes_late = 0;       // arrived after frames they would have shaped were out
  std::uint64_t gap_samples = 0;         // audio declared missing (xruns, network loss)
  std::uint64_t nonfinite_samples = 0;   // NaN/Inf samples (analysed as silence)
  std::uint64_t provisional_frames = 0;  // released (latency reached) before they were final
  std::uint64_t slew_limited_frames = 0; // frames where the continuity limit changed a channel
  std::uint64_t jali_keys = 0;           // JA/LI keys applied
  // Motion-curve pulses the frame sampler had no room for (its capacity is fixed): frames that
  // needed them are wrong, so anything above 0 is reported (stats line, jali render).
  std::uint64_t pulses_dropped = 0;
};

class VoicePipeline {
 public:
  explicit VoicePipeline(const PipelineConfig& config);
  ~VoicePipeline();
  VoicePipeline(const VoicePipeline&) = delete;
  VoicePipeline& operator=(const VoicePipeline&) = delete;

  // Phoneme events in media-time order (start of each ≥ end of the previous, as aligners emit).
  // Returns false (and counts) when the event is rejected.
  bool push_phoneme(const PhonemeEvent& event) noexcept;
  // A tentative phoneme (heard, not final: a recognizer's unstable tail, the last one open):
  // shown by provisional frames only, until the next set. `first` starts a new set, replacing
  // the previous one. Needs a look-ahead with the provisional preview; ignored otherwise.
  void push_tentative(const PhonemeEvent& event, bool first) noexcept;
  // The next samples of the stream's audio (mono, sample_rate).
  void push_audio(std::span<const float> samples) noexcept;
  // `samples` of audio are missing (device xrun, lost packets): media time advances, the gap is
  // analysed as silence and counted, later phonemes keep their times.
  void push_gap(std::uint64_t samples) noexcept;
  // No more input: everything pending becomes final.
  void finish() noexcept;

  // Writes the frames released so far (in order) into `out`; returns how many. Frames not
  // taken stay queued for the next call.
  std::size_t pull_frames(std::span<Frame> out) noexcept;

  // Live controls (docs/engine.md, "Live controls"). The owning thread, between pull_frames
  // calls; none allocates. They change only frames not released yet, so output stays in order.
  //
  // JA/LI override 0..1, or std::nullopt to release it (back to the audio-driven or default
  // value). Takes effect from the last released frame as a smoothstep crossfade lasting
  // jali_ramp seconds: frame k+1 already moves, the override is reached jali_ramp later, no jump.
  // False (nothing changed): a value outside 0..1 or not finite.
  bool set_ja_override(std::optional<float> value) noexcept;
  bool set_li_override(std::optional<float> value) noexcept;
  // Look-ahead L for the frames not released yet. False (nothing changed): outside 0..10 s, or an
  // offline pipeline. No frame is re-emitted or skipped: a larger L holds the next frames back
  // until the audio reaches t_k + L_new (the output pauses for about the difference); a smaller
  // L releases the frames that are now due at once (a burst on the next pull).
  bool set_latency(double seconds) noexcept;
  std::optional<double> latency() const noexcept;
  // Muted: released frames are neutral - every viseme 0, jaw 0 (JA/LI keep their values: they are
  // the style, not a shape) - reached through the slew limit (max_slew_per_second, ~2 frames at
  // 60 fps), so muting and unmuting fade rather than jump. Audio and phonemes keep being consumed
  // and media time advances, so unmuting resumes in sync with the speech.
  void set_muted(bool muted) noexcept;
  bool muted() const noexcept;

  // Media time of the audio pushed so far (samples / rate, gaps included).
  MediaTime audio_time() const noexcept;
  // How far ahead of a frame the model can look at most (longest onset + context + analysis
  // look-ahead): with latency >= horizon() and phonemes on time, streaming == offline.
  double horizon() const noexcept;
  const PipelineCounters& counters() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jali
