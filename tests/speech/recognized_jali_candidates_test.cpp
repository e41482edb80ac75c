// Recognized phonemes (stress_known = false: the phone recognizer knows no lexical stress) as
// JA/LI candidates: every voiced vowel is measured, with the fricatives and plosives next to it;
// a recognized "vowel" without a voiced frame gives no key. Aligned phonemes keep the rule of
// §4.3 (only lexically stressed vowels and their consonant neighbours).
#include <catch2/catch.hpp>

#include "analysis/jali_estimator.h"
#include "runtime/speech/pocketsphinx_recognizer.h"
#include "support/corpus_utterance.h"

using namespace jali;

namespace {

PhonemeEvent ev(Phoneme p, double start, double end, bool stress_known, Stress stress = Stress::None) {
  PhonemeEvent e;
  e.phoneme = p;
  e.stress = stress;
  e.start = MediaTime{start};
  e.end = MediaTime{end};
  e.stress_known = stress_known;
  return e;
}

// 10 ms frames over [0, seconds): voiced at 120 Hz except in [unvoiced_from, unvoiced_to).
std::vector<FeatureFrame> frames(double seconds, double unvoiced_from, double unvoiced_to) {
  std::vector<FeatureFrame> out;
  for (int i = 0; i * 0.01 < seconds; ++i) {
    FeatureFrame f;
    f.t = MediaTime{i * 0.01 + 0.005};
    const bool voiced = !(f.t.seconds >= unvoiced_from && f.t.seconds < unvoiced_to);
    f.voiced = voiced;
    f.f0_hz = voiced ? 120.0f : 0.0f;
    f.intensity_db = 60.0f + static_cast<float>(i % 7);
    f.hf_intensity_db = 40.0f;
    out.push_back(f);
  }
  return out;
}

}  // namespace

TEST_CASE("recognized vowels of unknown stress are JA/LI candidates, aligned unstressed ones are not",
          "[speech][recognizer][jali]") {
  const JaliEstimatorConfig config;
  for (const bool known : {true, false}) {
    // s AX t: an unstressed (or, recognized, unknown-stress) vowel between a fricative and a plosive.
    const std::vector<PhonemeEvent> events = {
        ev(Phoneme::s, 0.0, 0.1, known), ev(Phoneme::AX, 0.1, 0.2, known), ev(Phoneme::t, 0.2, 0.3, known)};
    const auto expect_vowel = known ? CandidateKind::None : CandidateKind::Vowel;
    const auto expect_fricative = known ? CandidateKind::None : CandidateKind::Fricative;
    const auto expect_plosive = known ? CandidateKind::None : CandidateKind::Plosive;
    CHECK(candidate_kind(events, 0, true, config) == expect_fricative);
    CHECK(candidate_kind(events, 1, true, config) == expect_vowel);
    CHECK(candidate_kind(events, 2, true, config) == expect_plosive);
  }
  // A known stressed vowel stays a candidate either way.
  const std::vector<PhonemeEvent> stressed = {ev(Phoneme::AE, 0.0, 0.1, true, Stress::Primary)};
  CHECK(candidate_kind(stressed, 0, true, config) == CandidateKind::Vowel);
}

TEST_CASE("a recognized vowel without a voiced frame gives no JA/LI key", "[speech][recognizer][jali]") {
  const JaliEstimatorConfig config;
  // m AE m EH m: the EH (0.3-0.4 s) lies in unvoiced audio.
  const auto audio = frames(0.6, 0.3, 0.4);
  for (const bool known : {true, false}) {
    const std::vector<PhonemeEvent> events = {
        ev(Phoneme::m, 0.0, 0.1, known),
        ev(Phoneme::AE, 0.1, 0.2, known, known ? Stress::Primary : Stress::None),
        ev(Phoneme::m, 0.2, 0.3, known),
        ev(Phoneme::EH, 0.3, 0.4, known, known ? Stress::Primary : Stress::None),
        ev(Phoneme::m, 0.4, 0.6, known)};
    for (const StatsMode mode : {StatsMode::Running, StatsMode::Global}) {
      const auto keys = estimate_jali_keys(events, audio, mode, config);
      // Aligned: both stressed vowels key (the unvoiced one by its intensity). Recognized: only AE.
      REQUIRE(keys.size() == (known ? 2u : 1u));
      CHECK(keys[0].t.seconds == Approx(0.1));
      if (known) CHECK(keys[1].t.seconds == Approx(0.3));
    }
  }
}

TEST_CASE("the recognizer's events say that their stress is not known", "[speech][recognizer][jali]") {
  const AudioClip clip = jali::test::corpus_clip("human_alsa_front_left");
  const AlignedSpeech s = speech::recognize_clip(clip, speech::RecognizerConfig{}, 480);
  REQUIRE(!s.phonemes.empty());
  for (const auto& e : s.phonemes) CHECK_FALSE(e.stress_known);
}
