#pragma once
// The fuzzers' check of what a phoneme-file reader returned: finite times, every phoneme longer
// than nothing, each starting exactly where the one before ended. Aborts (a fuzzer finding)
// otherwise.
#include <cmath>
#include <cstdlib>

#include "coarticulation/vocabulary/aligned_speech.h"

inline void require_contiguous(const jali::AlignedSpeech& s) {
  double t = s.phonemes.empty() ? 0.0 : s.phonemes.front().start.seconds;
  for (const jali::PhonemeEvent& e : s.phonemes) {
    if (!std::isfinite(e.start.seconds) || !std::isfinite(e.end.seconds)) std::abort();
    if (!(e.end.seconds > e.start.seconds) || std::abs(e.start.seconds - t) > 1e-9) std::abort();
    t = e.end.seconds;
  }
}
