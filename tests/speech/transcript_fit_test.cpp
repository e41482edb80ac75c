// The check that a transcript fits its audio (runtime/speech/transcript_fit.h): its phoneme rate
// over the sound and its alignment score against the phone loop.
#include <catch2/catch.hpp>

#include "runtime/pipeline/speech_fit.h"
#include "runtime/speech/transcript_fit.h"

using namespace jali;

TEST_CASE("transcript fit: phonemes per second of sound and the score against the phone loop",
          "[speech][fit]") {
  SpeechFit fit;
  fit.sound_seconds = 2.0;
  fit.speech_phonemes = 24;  // 12 per second: speech
  speech::AlignmentQuality q;
  q.frames = 200;
  q.acoustic_score_per_frame = -3.0;
  CHECK(speech::transcript_fit_warnings(q, -1.0, fit).empty());

  fit.speech_phonemes = 60;  // 30 per second
  auto w = speech::transcript_fit_warnings(q, -1.0, fit);
  REQUIRE(w.size() == 1);
  CHECK(
      w[0].find(
          "the transcript is far too long for the audio: 60 phonemes for 2.00 s of sound (30.0 per second") ==
      0);
  fit.speech_phonemes = 6;  // 3 per second
  w = speech::transcript_fit_warnings(q, -1.0, fit);
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("the transcript is far too short") == 0);

  fit.speech_phonemes = 24;
  q.acoustic_score_per_frame = -6.5;  // 5.5 below the phone loop
  w = speech::transcript_fit_warnings(q, -1.0, fit);
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("the transcript fits the audio poorly: its alignment scores 5.5 per frame below") == 0);
}
