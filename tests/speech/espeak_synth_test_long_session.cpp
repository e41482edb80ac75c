// espeak-ng used for a long time in one process (runtime/speech/espeak_session.h): G2P and
// synthesis interleaved many times, as `jali say --stdin` or a server does. espeak-ng 1.51 lost
// the first phoneme events of a synthesis after G2P had selected the voice ~24 times, and hung
// in its second espeak_Terminate (docs/tts.md). This file sorts after espeak_synth_test.cpp on
// purpose: its syntheses must not run before the corpus test, whose audio is compared sample for
// sample and, in 1.51, depends on what the process synthesized before.
#include <catch2/catch.hpp>

#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include "runtime/speech/espeak_g2p.h"
#include "runtime/speech/espeak_session.h"
#include "runtime/speech/espeak_synth.h"

using namespace jali;

namespace {
const std::string kSentence = "Bob bought my mom a pumpkin pie.";
// espeak-ng 1.51 en-us phoneme events of kSentence, pauses included.
const std::vector<std::string> kEvents = {"b", "0", "b", "b",  "O:", "t", "m", "aI",
                                          "m", "0", "m", "a#", "p",  "V", "m", "p",
                                          "k", "I", "n", "p",  "aI", "_:", "_"};

std::vector<std::string> mnemonics(const SynthesizedSpeech& s) {
  std::vector<std::string> v;
  for (const auto& e : s.events) v.push_back(e.mnemonic);
  return v;
}

std::string spell(const std::vector<PlannedWord>& words) {
  std::string s;
  for (const auto& w : words) s += w.espeak + ' ';
  return s;
}

void check_complete(const SynthesizedSpeech& s) {
  CHECK(mnemonics(s) == kEvents);
  REQUIRE(s.speech.words.size() == 7);
  CHECK(s.speech.words[0].text == "Bob");
  CHECK(s.stress_unmatched == 0);
  CHECK(s.unmapped.empty());
}
}  // namespace

TEST_CASE("espeak long session: 440 G2P calls interleaved with 61 syntheses, every event kept",
          "[speech][espeak][g2p]") {
  const std::string g2p_text = "Hello world, my name is Bob.";  // 6 words: 6 translations
  const std::string g2p_expected = spell(text_to_phonemes(g2p_text));
  const auto t0 = std::chrono::steady_clock::now();
  int g2p_calls = 0;
  int syntheses = 0;
  for (int round = 0; round < 60; ++round) {
    INFO("round " << round);
    for (int k = 0; k < 4; ++k, ++g2p_calls) REQUIRE(spell(text_to_phonemes(g2p_text)) == g2p_expected);
    const SynthesizedSpeech s = synthesize(kSentence);
    ++syntheses;
    check_complete(s);
  }
  // 200 G2P calls in a row (1200 voice selections before the fix), then a synthesis.
  for (int k = 0; k < 200; ++k, ++g2p_calls) REQUIRE(spell(text_to_phonemes(g2p_text)) == g2p_expected);
  check_complete(synthesize(kSentence));
  ++syntheses;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "espeak long session: " << g2p_calls << " G2P calls (" << 6 * g2p_calls
            << " word translations), " << syntheses << " syntheses, all " << kEvents.size()
            << " phoneme events each, in " << seconds << " s\n";
  CHECK(g2p_calls >= 200);
  CHECK(syntheses >= 50);
}

TEST_CASE("espeak long session: G2P switching voices between syntheses keeps every event",
          "[speech][espeak][g2p]") {
  // Each change of voice queues a command only a synthesis consumes; the session empties the
  // queue every EspeakSession::kMaxQueuedVoiceChanges changes.
  G2POptions gb;
  gb.voice = "en-gb-x-rp";
  for (int round = 0; round < 3; ++round) {
    INFO("round " << round);
    for (int k = 0; k < 100; ++k) {
      REQUIRE(text_to_phonemes("water", gb).size() == 1);
      REQUIRE(text_to_phonemes("water").size() == 1);
    }
    check_complete(synthesize(kSentence));
  }
  // Each voice still gives its own phonemes after all the switching (RP w O: t a#, en-us w O: t #3).
  CHECK(text_to_phonemes("water", gb)[0].espeak != text_to_phonemes("water")[0].espeak);
}

TEST_CASE("espeak long session: an unknown voice between syntheses leaves the next one whole",
          "[speech][espeak]") {
  SynthOptions bad;
  bad.voice = "xx-nothing";
  for (int k = 0; k < 30; ++k) CHECK_THROWS_AS(synthesize(kSentence, bad), EspeakError);
  check_complete(synthesize(kSentence));
}
