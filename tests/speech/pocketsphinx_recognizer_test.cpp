// PhoneRecognizer contract: clear errors at construction, silence, event contiguity over search
// restarts, nothing printed to stderr by pocketsphinx.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "support/pocketsphinx_test_corpus.h"
#include "runtime/speech/pocketsphinx_recognizer.h"

using namespace jali;
using namespace jali::speech;

namespace {

// Runs `f` with file descriptor 2 sent to a temporary file; returns what was written there.
template <typename F>
std::string capture_stderr(F&& f) {
  std::fflush(stderr);
  FILE* tmp = std::tmpfile();
  const int saved = dup(2);
  dup2(fileno(tmp), 2);
  f();
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::string out;
  std::rewind(tmp);
  for (int c; (c = std::fgetc(tmp)) != EOF;) out.push_back(static_cast<char>(c));
  std::fclose(tmp);
  return out;
}

void require_contiguous(const std::vector<TimedPhonemeEvent>& ev, double duration) {
  REQUIRE_FALSE(ev.empty());
  CHECK(ev.front().event.start.seconds == 0.0);
  for (std::size_t i = 1; i < ev.size(); ++i) {
    REQUIRE(ev[i].event.start == ev[i - 1].event.end);
    REQUIRE(ev[i].event.end > ev[i].event.start);
    REQUIRE(ev[i].available >= ev[i - 1].available);
  }
  CHECK(ev.back().event.end.seconds == Approx(duration));
}

}  // namespace

TEST_CASE("recognizer: a missing model is one clear error naming the path", "[speech][recognizer]") {
  RecognizerConfig config;
  config.model.acoustic_model = "/nonexistent/en-us";
  try {
    PhoneRecognizer r(config);
    FAIL("constructed without a model");
  } catch (const RecognizerError& e) {
    const std::string what = e.what();
    CHECK(what.find("/nonexistent/en-us") != std::string::npos);
    CHECK(what.find("not found") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  RecognizerConfig no_lm;
  no_lm.model.phone_lm = "/nonexistent/phone.lm.bin";
  CHECK_THROWS_WITH(PhoneRecognizer(no_lm), Catch::Contains("phone language model") &&
                                                Catch::Contains("/nonexistent/phone.lm.bin"));
}

TEST_CASE("recognizer: bad configuration values are refused", "[speech][recognizer]") {
  RecognizerConfig rate;
  rate.sample_rate = 4000;
  CHECK_THROWS_AS(PhoneRecognizer(rate), std::invalid_argument);
  RecognizerConfig stability;
  stability.stability_seconds = -0.1;
  CHECK_THROWS_AS(PhoneRecognizer(stability), std::invalid_argument);
  RecognizerConfig utterance;
  utterance.max_utterance_seconds = 0.0;
  CHECK_THROWS_AS(PhoneRecognizer(utterance), std::invalid_argument);
}

TEST_CASE("recognizer: digital silence gives only pauses, covering the stream", "[speech][recognizer]") {
  RecognizerConfig config;
  config.sample_rate = 48000;
  PhoneRecognizer r(config);
  const std::vector<float> block(480, 0.0f);
  for (int i = 0; i < 100; ++i) r.process(block);
  r.finish();
  r.process(block);  // ignored after finish
  std::vector<TimedPhonemeEvent> ev;
  r.pop_events(ev);
  require_contiguous(ev, 1.0);
  for (const auto& e : ev) CHECK(e.event.phoneme == Phoneme::Silence);
  CHECK(r.audio_time().seconds == Approx(1.0));
  CHECK(r.pop_events(ev) == 0);
}

TEST_CASE("recognizer: a long stream restarts its search in pauses and stays contiguous",
          "[speech][recognizer]") {
  const AudioClip speech = jali::test::corpus_clip("flite_slt_fricative");
  RecognizerConfig config;
  config.sample_rate = speech.sample_rate;
  config.max_utterance_seconds = 3.0;
  PhoneRecognizer r(config);
  const std::vector<float> pause(static_cast<std::size_t>(speech.sample_rate / 2), 0.0f);  // 0.5 s
  double duration = 0;
  std::vector<TimedPhonemeEvent> ev;
  const std::size_t block = static_cast<std::size_t>(speech.sample_rate / 100);
  for (int rep = 0; rep < 4; ++rep) {
    for (std::size_t i = 0; i < speech.samples.size(); i += block)
      r.process(std::span<const float>(speech.samples).subspan(i, std::min(block, speech.samples.size() - i)));
    r.process(pause);
    duration += speech.duration_seconds() + 0.5;
    r.pop_events(ev);
  }
  r.finish();
  r.pop_events(ev);
  CHECK(r.counters().utterances >= 3);  // 11 s of audio, restart after 3 s in a pause
  require_contiguous(ev, duration);
  std::size_t spoken = 0;
  for (const auto& e : ev) spoken += e.event.phoneme != Phoneme::Silence ? 1 : 0;
  CHECK(spoken >= 4 * 10);  // each repetition has 21 phones; the recognizer finds most of them
}

TEST_CASE("recognizer: pocketsphinx prints nothing to stderr", "[speech][recognizer]") {
  const AudioClip clip = jali::test::corpus_clip("human_alsa_front_left");
  AlignedSpeech result;
  const std::string err = capture_stderr([&] { result = recognize_clip(clip, RecognizerConfig{}, 480); });
  CHECK(err.empty());
  CHECK_FALSE(result.phonemes.empty());
}

TEST_CASE("recognizer: tentative sets add the unstable tail and leave the final events unchanged",
          "[speech][recognizer]") {
  const AudioClip clip = jali::test::corpus_clip("espeak_bilabial");
  const std::size_t block = static_cast<std::size_t>(clip.sample_rate / 100);
  RecognizerConfig plain;
  RecognizerConfig tentative;
  tentative.tentative = true;
  std::vector<TimedPhonemeEvent> a, b;
  const AlignedSpeech without = recognize_clip(clip, plain, block, &a);
  const AlignedSpeech with = recognize_clip(clip, tentative, block, &b);
  // The final events are the same, in the same order, with the same availability.
  std::vector<TimedPhonemeEvent> finals;
  for (const auto& t : b)
    if (!t.tentative) finals.push_back(t);
  REQUIRE(finals.size() == a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(finals[i].event.phoneme == a[i].event.phoneme);
    CHECK(finals[i].event.start == a[i].event.start);
    CHECK(finals[i].event.end == a[i].event.end);
    CHECK(finals[i].available == a[i].available);
  }
  REQUIRE(with.phonemes.size() == without.phonemes.size());
  // Each set: contiguous, starting where the final events so far end, never beyond the audio
  // heard when it was made; and sets come often (about one per block of speech).
  std::size_t sets = 0, tentative_spoken = 0;
  double final_end = 0.0, set_end = 0.0;
  for (const auto& t : b) {
    if (!t.tentative) {
      final_end = t.event.end.seconds;
      continue;
    }
    if (t.first) {
      ++sets;
      CHECK(t.event.start.seconds == Approx(final_end).margin(1e-9));
    } else {
      CHECK(t.event.start.seconds == Approx(set_end).margin(1e-9));
    }
    CHECK(t.event.end > t.event.start);
    CHECK(t.event.end.seconds <= t.available.seconds + 1e-9);
    set_end = t.event.end.seconds;
    tentative_spoken += t.event.phoneme != Phoneme::Silence ? 1 : 0;
  }
  INFO("tentative sets " << sets << ", spoken tentative events " << tentative_spoken);
  CHECK(sets > clip.duration_seconds() * 30);
  CHECK(tentative_spoken > 100);
}
