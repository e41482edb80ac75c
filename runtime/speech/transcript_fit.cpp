#include "runtime/speech/transcript_fit.h"

#include <cstdio>

namespace jali::speech {

std::vector<std::string> transcript_fit_warnings(const AlignmentQuality& quality,
                                                 double phone_loop_score_per_frame, const SpeechFit& fit,
                                                 const TranscriptFitConfig& config) {
  std::vector<std::string> out;
  char line[320];
  if (fit.sound_seconds > 0.0 && fit.speech_phonemes > 0) {
    const double rate = static_cast<double>(fit.speech_phonemes) / fit.sound_seconds;
    if (rate > config.max_phonemes_per_second || rate < config.min_phonemes_per_second) {
      std::snprintf(line, sizeof line,
                    "the transcript is far too %s for the audio: %zu phonemes for %.2f s of sound "
                    "(%.1f per second; speech has %.0f to %.0f): is it the text of this audio?",
                    rate > config.max_phonemes_per_second ? "long" : "short", fit.speech_phonemes,
                    fit.sound_seconds, rate, config.min_phonemes_per_second, config.max_phonemes_per_second);
      out.push_back(line);
    }
  }
  const double deficit = phone_loop_score_per_frame - quality.acoustic_score_per_frame;
  if (quality.frames > 0 && deficit > config.max_score_deficit) {
    std::snprintf(
        line, sizeof line,
        "the transcript fits the audio poorly: its alignment scores %.1f per frame below the "
        "best free phone sequence (true transcripts: less than %.1f): is it the text of this audio?",
        deficit, config.max_score_deficit);
    out.push_back(line);
  }
  return out;
}

}  // namespace jali::speech
