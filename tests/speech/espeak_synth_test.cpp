// espeak-ng synthesis with phoneme timing (runtime/speech/espeak_synth.h), checked against the
// dev corpus utterance made with the same library and settings (tests/data/corpus/README.md).
#define CATCH_CONFIG_EXTERNAL_INTERFACES  // a listener (FirstSynthesis) outside catch_main.cpp
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "coarticulation/vocabulary/phoneme_classes.h"
#include "support/corpus_utterance.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/speech/espeak_session.h"
#include "runtime/speech/espeak_synth.h"

using namespace jali;

namespace {

std::vector<Phoneme> spoken(const AlignedSpeech& s) {
  std::vector<Phoneme> v;
  for (const auto& p : s.phonemes)
    if (!is(p.phoneme, kPause)) v.push_back(p.phoneme);
  return v;
}

void check_contiguous(const SynthesizedSpeech& s) {
  REQUIRE_FALSE(s.speech.phonemes.empty());
  CHECK(s.speech.phonemes.front().start.seconds == 0.0);
  for (std::size_t i = 1; i < s.speech.phonemes.size(); ++i) {
    CHECK(s.speech.phonemes[i].start == s.speech.phonemes[i - 1].end);
    CHECK(s.speech.phonemes[i].end > s.speech.phonemes[i].start);
  }
  CHECK(s.speech.phonemes.back().end.seconds ==
        Approx(static_cast<double>(s.samples.size()) / s.sample_rate).margin(1e-12));
}

// espeak-ng's wave generator keeps state that nothing resets (docs/tts.md): only the first
// synthesis of a process matches the corpus WAV, which a fresh espeak-ng made. So when the corpus
// test is to run, its synthesis is made before any test case, whatever order they run in.
constexpr const char* kCorpusTest = "synth: the corpus sentence, sample for sample, with espeak-ng's phonemes and words";
// The corpus tool gave espeak-ng the line with its newline, rate 175, pitch 50, range 50,
// amplitude 100, word gap 0: our defaults.
constexpr const char* kCorpusLine = "Bob bought my mom a pumpkin pie.\n";

std::optional<SynthesizedSpeech>& first_synthesis() {
  static std::optional<SynthesizedSpeech> s;
  return s;
}

struct FirstSynthesis : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testRunStarting(const Catch::TestRunInfo&) override {
    for (const auto& t : Catch::filterTests(Catch::getAllTestCasesSorted(*m_config), m_config->testSpec(), *m_config))
      if (t.name == kCorpusTest) {
        try {
          first_synthesis() = synthesize(kCorpusLine);
        } catch (...) {
          // The test synthesizes again and reports the error.
        }
        return;
      }
  }
};
CATCH_REGISTER_LISTENER(FirstSynthesis)

}  // namespace

TEST_CASE(kCorpusTest) {
  const auto s = first_synthesis() ? *first_synthesis() : synthesize(kCorpusLine);
  const AudioClip wav = jali::test::corpus_clip("espeak_bilabial");
  CHECK(s.sample_rate == 22050);
  REQUIRE(s.samples.size() == wav.samples.size());
  double worst = 0;
  for (std::size_t i = 0; i < s.samples.size(); ++i)
    worst = std::max(worst, static_cast<double>(std::fabs(s.samples[i] - wav.samples[i])));
  CHECK(worst <= 1.0 / 32768.0);

  // The same phonemes as the corpus TextGrid (made from the same synthesis).
  const AlignedSpeech truth = read_phoneme_file(jali::test::corpus("espeak_bilabial.TextGrid"));
  CHECK(spoken(s.speech) == spoken(truth));
  check_contiguous(s);
  CHECK(s.speech.notation == "espeak");
  CHECK(s.unmapped.empty());
  CHECK(s.stress_unmatched == 0);

  // Words and function words.
  REQUIRE(s.speech.words.size() == 7);
  CHECK(s.speech.words[0].text == "Bob");
  CHECK(s.speech.words[6].text == "pie.");
  CHECK(s.speech.words[2].destressed);  // my
  CHECK(s.speech.words[4].destressed);  // a
  CHECK_FALSE(s.speech.words[5].destressed);
  // Lexical stress as espeak-ng's trace has it: Bob b'0b, pumpkin p'Vmpkin, my unstressed.
  const auto& ph = s.speech.phonemes;
  auto first_of_word = [&](std::uint32_t w) {
    for (std::size_t i = 0; i < ph.size(); ++i)
      if (ph[i].word == w) return i;
    return ph.size();
  };
  CHECK(ph[first_of_word(0) + 1].phoneme == Phoneme::AA);
  CHECK(ph[first_of_word(0) + 1].stress == Stress::Primary);
  CHECK(ph[first_of_word(2) + 1].stress == Stress::None);
  CHECK(ph[first_of_word(5) + 1].stress == Stress::Primary);
  CHECK(ph[first_of_word(5) + 1].phoneme == Phoneme::UX);
  for (const auto& p : ph) {
    if (is(p.phoneme, kPause)) {
      CHECK(p.word == PhonemeEvent::kNoWord);
    } else {
      REQUIRE(p.word < s.speech.words.size());
      CHECK(p.start >= s.speech.words[p.word].start);
      CHECK(p.end <= s.speech.words[p.word].end);
    }
  }
}

TEST_CASE("synth: every phoneme starts at its espeak-ng phoneme event") {
  const auto s = synthesize("Bob bought my mom a pumpkin pie.");
  // The bilabials in event order: b b b m m m p m p p (Bob bought my mom a pumpkin pie).
  std::vector<double> event_starts;
  for (const auto& e : s.events)
    if (e.mnemonic == "b" || e.mnemonic == "m" || e.mnemonic == "p")
      event_starts.push_back(static_cast<double>(e.sample) / s.sample_rate);
  std::vector<double> starts;
  for (const auto& p : s.speech.phonemes)
    if (is(p.phoneme, kBilabial)) starts.push_back(p.start.seconds);
  REQUIRE(event_starts.size() == 10);
  REQUIRE(starts.size() == event_starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) CHECK(starts[i] == Approx(event_starts[i]).margin(1e-12));
}

TEST_CASE("synth: a multi-word dictionary entry is shared out between its words") {
  const auto s = synthesize("People of the world");
  REQUIRE(s.speech.words.size() == 4);
  CHECK(s.speech.words[1].text == "of");
  CHECK(s.speech.words[2].text == "the");
  CHECK(s.speech.words[1].end == s.speech.words[2].start);
  for (const auto& p : s.speech.phonemes) {
    if (p.phoneme == Phoneme::v) CHECK(p.word == 1u);
    if (p.phoneme == Phoneme::D) CHECK(p.word == 2u);
  }
  check_contiguous(s);
}

TEST_CASE("synth: numbers and symbols are spoken and belong to their word") {
  const auto s = synthesize("I owe you $42, Dr. Who!");
  REQUIRE(s.speech.words.size() == 6);
  CHECK(s.speech.words[3].text == "$42,");
  std::size_t in_number = 0;
  for (const auto& p : s.speech.phonemes) in_number += p.word == 3u;
  CHECK(in_number >= 10);  // forty two dollars
  check_contiguous(s);
  CHECK(s.unmapped.empty());
}

TEST_CASE("synth: blank text is silence of length zero, bad input is a clear error") {
  const auto s = synthesize(" \n\t ");
  CHECK(s.samples.empty());
  CHECK(s.speech.phonemes.empty());
  CHECK(s.speech.duration.seconds == 0.0);
  CHECK_THROWS_WITH(synthesize("bad \xFF"), "text: byte 4: invalid UTF-8 sequence (expected UTF-8 text)");
  SynthOptions o;
  o.rate_wpm = 10;
  CHECK_THROWS_WITH(synthesize("hello", o), "text: speaking rate (words per minute) 10 is outside 80..450");
  o = {};
  o.voice = "xx-nothing";
  CHECK_THROWS_AS(synthesize("hello", o), EspeakError);
  // A control character or NUL does not cut the text short.
  const auto t = synthesize(std::string("one\0two", 7));
  CHECK(t.speech.words.size() == 2);
}

TEST_CASE("synth: a slower rate stretches the same phonemes") {
  SynthOptions slow;
  slow.rate_wpm = 100;
  const auto a = synthesize("Maybe tomorrow");
  const auto b = synthesize("Maybe tomorrow", slow);
  CHECK(spoken(a.speech) == spoken(b.speech));
  CHECK(b.speech.duration.seconds > 1.4 * a.speech.duration.seconds);
}
