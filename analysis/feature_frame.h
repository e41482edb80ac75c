#pragma once
// Per-frame speech features and the configuration of the streaming feature extractor.
// Conventions follow Praat (Boersma & Weenink), whose "To Pitch" and "To Intensity" the
// analysis replicates (docs/analysis.md):
//  * sample n (0-based) of a stream covers [n/fs, (n+1)/fs) and stands for its centre
//    (n + 0.5)/fs, as in a Praat Sound (x1 = 0.5/fs);
//  * frame k describes the sound centred at t_k = k * step (seconds of media time).
#include <cstdint>

#include "coarticulation/vocabulary/media_time.h"

namespace jali {

// Praat writes -300 dB for a window with (near) zero energy (Sound_to_Intensity: intensity
// < 1e-30 Pa^2 → -300 dB). Kept as is so our frames compare 1:1 with Praat's.
inline constexpr float kSilenceDb = -300.0f;

struct FeatureFrame {
  MediaTime t;                        // frame centre, seconds
  float f0_hz = 0.0f;                 // fundamental frequency; 0 when unvoiced
  bool voiced = false;                // voicing decision of the pitch path
  float intensity_db = kSilenceDb;    // dB re 2e-5 Pa (mean-subtracted, Kaiser window)
  float hf_intensity_db = kSilenceDb; // same measure restricted to the high band
};

namespace analysis {
class TableInterner;
}

struct FeatureConfig {
  int sample_rate = 0;                 // Hz, 16000 .. 48000 (validated)
  double step = 0.01;                  // frame step, seconds (0.001 .. 0.05)

  // Pitch: Praat "To Pitch (ac)" defaults (Sound_to_Pitch(): periodsPerWindow 3,
  // 15 candidates, silence 0.03, voicing 0.45, octave 0.01, octave jump 0.35, V/UV 0.14).
  double pitch_floor_hz = 75.0;
  double pitch_ceiling_hz = 600.0;
  int max_candidates = 15;
  double silence_threshold = 0.03;
  double voicing_threshold = 0.45;
  double octave_cost = 0.01;
  double octave_jump_cost = 0.35;
  double voiced_unvoiced_cost = 0.14;
  // The Viterbi path is decided with a fixed lag: frame k is final once frame
  // k + pitch_lookahead_frames has been analysed (Praat decides on the whole sound).
  // This lag adds pitch_lookahead_frames * step to the runtime's horizon.
  int pitch_lookahead_frames = 10;
  // Pitch runs on the signal low-passed and decimated by D = floor(fs / this) (D >= 1),
  // i.e. at fs/D in [6, 12) kHz by default (6 kHz at 48 kHz, 8 kHz at 16 kHz): a 600 Hz
  // ceiling needs far less bandwidth, and it makes the autocorrelation FFTs 3-8x cheaper.
  // Voicing agreement with Praat on the dev corpus: 98.5 % at 6 kHz, 98.45 % at 8 kHz,
  // 99.1 % at the full rate (docs/analysis.md).
  double pitch_min_rate_hz = 6000.0;
  // Praat's silence threshold is relative to the peak of the whole sound, which a stream
  // cannot know. 0 (default) = the running peak of what has been analysed so far
  // (deterministic: it depends only on the samples up to the frame). > 0 = use this
  // absolute peak (|sample| units of the decimated pitch signal), e.g. an offline
  // caller's AnalysisSummary::pitch_peak from a first pass: then frames equal Praat's rule.
  double pitch_global_peak = 0.0;
  // Praat runs its second pass (Brent maximisation of the sinc-interpolated
  // autocorrelation) on every candidate before the path search: ~70 % of the analysis
  // time. false (default): the path runs on the first-pass estimates and only the chosen
  // candidate is refined; on the dev corpus this changes no voicing decision and F0 by
  // < 0.01 % (docs/analysis.md). true: exactly Praat's order.
  bool refine_all_pitch_candidates = false;

  // Intensity: Praat "To Intensity" with minimum pitch 100 Hz, subtract mean = yes.
  double intensity_min_pitch_hz = 100.0;

  // High-frequency intensity band [low, high] Hz, clipped to the sample rate:
  // low' = min(low, Nyquist/2), high' = min(high, Nyquist); edges are Hann-shaped over
  // +-hf_smoothing_hz, like Praat's "Filter (pass Hann band)".
  double hf_low_hz = 8000.0;
  double hf_high_hz = 20000.0;
  double hf_smoothing_hz = 100.0;

  // Optional: who shares the analysis's immutable tables among streams (analysis/shared_table.h);
  // null = each extractor keeps its own. The pipeline sets the process's (runtime/analysis_tables.h).
  analysis::TableInterner* table_interner = nullptr;

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// What the extractor did, for reports (`jali analyze` prints it) and for tests.
struct AnalysisSummary {
  double hf_low_hz = 0.0;             // band actually used
  double hf_high_hz = 0.0;
  double pitch_rate_hz = 0.0;         // sample rate of the pitch analysis
  int pitch_decimation = 1;
  double latency_seconds = 0.0;       // audio needed beyond t_k before frame k is out
  std::int64_t samples = 0;           // samples consumed
  std::int64_t frames = 0;            // frames emitted
  std::int64_t dropped_frames = 0;    // frames that did not fit the caller's output span
  std::int64_t nonfinite_samples = 0; // NaN/Inf samples, analysed as 0
  std::int64_t clipped_samples = 0;   // |x| >= 0.999 (reported only)
  double pitch_peak = 0.0;            // peak used for the silence threshold at the end
};

}  // namespace jali
