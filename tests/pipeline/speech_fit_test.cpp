// The checks that phonemes fit their audio (runtime/pipeline/speech_fit.h), on synthetic clips: a
// tone that sounds where speech is.
#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/pipeline/speech_fit.h"

using namespace jali;

namespace {

// `seconds` of audio at 16 kHz: a 200 Hz tone (-10 dB) in [on, off), faint noise elsewhere.
AudioClip tone_clip(double seconds, double on, double off) {
  AudioClip c;
  c.sample_rate = 16000;
  c.samples.resize(static_cast<std::size_t>(seconds * 16000));
  std::uint32_t seed = 1;
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    const double t = static_cast<double>(i) / 16000.0;
    seed = seed * 1664525u + 1013904223u;
    const double noise = 1e-4 * (static_cast<double>(seed >> 8) / (1 << 24) - 0.5);
    c.samples[i] = static_cast<float>(t >= on && t < off ? 0.45 * std::sin(2 * M_PI * 200 * t) : noise);
  }
  return c;
}

// Speech phonemes (one word) over [start, end), pauses around, up to `duration`.
AlignedSpeech speech_over(double start, double end, double duration) {
  AlignedSpeech s;
  s.duration = MediaTime{duration};
  auto push = [&](Phoneme p, double a, double b, std::uint32_t word) {
    PhonemeEvent e;
    e.phoneme = p;
    e.start = MediaTime{a};
    e.end = MediaTime{b};
    e.word = word;
    s.phonemes.push_back(e);
  };
  push(Phoneme::Silence, 0.0, start, PhonemeEvent::kNoWord);
  const int n = 8;
  for (int i = 0; i < n; ++i)
    push(i % 2 ? Phoneme::AA : Phoneme::m, start + (end - start) * i / n, start + (end - start) * (i + 1) / n,
         0);
  push(Phoneme::Silence, end, duration, PhonemeEvent::kNoWord);
  s.words.push_back(WordInterval{"mama", MediaTime{start}, MediaTime{end}, false});
  return s;
}

}  // namespace

TEST_CASE("speech fit: levels, noise floor and the sounding frames", "[speech][fit]") {
  const AudioClip c = tone_clip(4.0, 1.0, 3.0);
  const AudioLevels levels(c);
  CHECK(levels.frames() == 400);
  CHECK(levels.noise_floor_db() < -80.0);
  CHECK(levels.speech_level_db() == Approx(-10.0).margin(1.0));
  CHECK(levels.sounding_seconds(0.0, 4.0) == Approx(2.0).margin(0.011));
  CHECK(levels.sounding_seconds(0.0, 1.0) == 0.0);
  CHECK(levels.sounding_seconds(2.5, 3.5) == Approx(0.5).margin(0.011));
}

TEST_CASE("speech fit: phonemes over the sound raise no warning", "[speech][fit]") {
  const AudioClip c = tone_clip(4.0, 1.0, 3.0);
  const SpeechFit fit = measure_speech_fit(c, speech_over(1.0, 3.0, 4.0));
  CHECK(fit.last_speech_end == Approx(3.0));
  CHECK(fit.sound_after_speech == Approx(0.0).margin(0.011));
  CHECK(fit.speech_over_silence == 0.0);
  CHECK(fit.speech_phonemes == 8);
  CHECK(speech_fit_warnings(fit).empty());
}

TEST_CASE("speech fit: sound long after the last phoneme", "[speech][fit]") {
  const AudioClip c = tone_clip(5.0, 0.5, 4.5);
  const SpeechFit fit = measure_speech_fit(c, speech_over(0.5, 2.0, 5.0));
  CHECK(fit.sound_after_speech == Approx(2.5).margin(0.011));
  CHECK(fit.last_sound_end == Approx(4.5).margin(0.011));
  const auto w = speech_fit_warnings(fit);
  REQUIRE(w.size() == 1);
  CHECK(w[0] ==
        "the phonemes end at 2.00 s but the audio sounds for 2.50 s more (up to 4.50 s): do they belong to "
        "this audio?");

  // Under the threshold (1 s): no warning.
  CHECK(speech_fit_warnings(measure_speech_fit(c, speech_over(0.5, 3.7, 5.0))).empty());
  // No speech phonemes at all.
  AlignedSpeech none;
  none.phonemes.push_back(PhonemeEvent{});
  none.phonemes.back().end = MediaTime{5.0};
  const auto n = speech_fit_warnings(measure_speech_fit(c, none));
  REQUIRE(n.size() == 1);
  CHECK(n[0].find("there are no speech phonemes, but the audio sounds for 4.00 s") == 0);
}

TEST_CASE("speech fit: speech phonemes over silence", "[speech][fit]") {
  const AudioClip c = tone_clip(4.0, 0.5, 1.5);
  const SpeechFit fit = measure_speech_fit(c, speech_over(0.5, 3.5, 4.0));
  CHECK(fit.speech_over_silence == Approx(2.0).margin(0.011));
  CHECK(fit.first_silent_speech == Approx(1.5).margin(0.011));
  CHECK(fit.silent_words.empty());  // a third of the word sounds
  const auto w = speech_fit_warnings(fit);
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("2.00 s of speech phonemes lie over silence") == 0);

  const SpeechFit all = measure_speech_fit(tone_clip(4.0, 3.9, 4.0), speech_over(0.5, 3.5, 4.0));
  REQUIRE(all.silent_words.size() == 1);
  CHECK(speech_fit_warnings(all).at(0).find("words over silence: 'mama'") != std::string::npos);
}
