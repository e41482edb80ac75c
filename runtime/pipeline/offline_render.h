#pragma once
// The offline render: a whole audio clip and its aligned phonemes through one VoicePipeline
// (the very code the streaming engine runs), plus what only an offline caller wants: the list
// of articulations, the sparse key curves per viseme and for JA/LI, and the constraint audit.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "coarticulation/articulation.h"
#include "coarticulation/vocabulary/frame.h"
#include "coarticulation/vocabulary/audio_clip.h"
#include "runtime/pipeline/keyed_channel.h"
#include "coarticulation/vocabulary/aligned_speech.h"
#include "runtime/pipeline/voice_pipeline.h"

namespace jali {

struct RenderOptions {
  double fps = 60.0;
  StatsMode stats = StatsMode::Global;  // the paper measured over the whole clip (§4.3)
  bool audio_driven_jali = true;
  std::optional<float> ja_override;
  std::optional<float> li_override;
  bool audit = false;
};

struct AuditRow {
  std::string name;  // e.g. "constraint 1: bilabials close the lips"
  std::size_t held = 0;
  std::size_t checked = 0;
};

struct AuditSummary {
  std::vector<AuditRow> rows;
  std::vector<std::string> misses;  // one line per phoneme that failed, with its time
};

struct RenderResult {
  double fps = 60.0;
  double duration = 0.0;        // seconds: the longer of audio and phoneme file
  std::size_t phoneme_count = 0;
  std::size_t word_count = 0;
  double speech_seconds = 0.0;  // total duration of non-pause phonemes
  std::vector<Articulation> articulations;
  std::vector<KeyedChannel> channels;  // viseme curves in table order, then "ja", "li"
  std::size_t viseme_key_count = 0;
  std::size_t ja_key_count = 0;
  std::size_t li_key_count = 0;
  std::string jali_source;  // "audio (global statistics)", "override", ...
  // The high-frequency band [low, high] Hz whose intensity the JA/LI analysis measured
  // (docs/analysis.md: 8-20 kHz, or the highest band the sample rate allows); nullopt when JA/LI
  // did not come from the audio (--constant-jali).
  std::optional<std::array<double, 2>> hf_band_hz;
  double mean_ja = 0.0;
  double mean_li = 0.0;
  std::vector<Frame> frames;
  PipelineCounters counters;
  std::optional<AuditSummary> audit;

  double keys_per_speech_second() const {
    return speech_seconds > 0.0 ? static_cast<double>(viseme_key_count) / speech_seconds : 0.0;
  }
};

// Throws InputError if the phonemes reach far beyond the audio (more than 0.5 s) — the two
// files do not belong together.
RenderResult render_aligned_speech(const AudioClip& clip, const AlignedSpeech& speech,
                                   const RenderOptions& options);

}  // namespace jali
