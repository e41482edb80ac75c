#pragma once
// Test helper: deterministic pseudo-random "speech" (words of 1-6 phonemes drawn from the whole
// inventory, durations 15-250 ms, de-stressed words, pauses), for property tests.
#include <cstdint>
#include <random>
#include <vector>

#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/vocabulary/phoneme_classes.h"

namespace jali::test {

inline std::vector<PhonemeEvent> random_speech(std::uint32_t seed, int words) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> phon(0, static_cast<int>(Phoneme::ER) + 24);  // vowels + consonants
  std::uniform_real_distribution<double> dur(0.015, 0.25);
  std::uniform_int_distribution<int> len(1, 6);
  std::uniform_int_distribution<int> coin(0, 9);
  std::vector<PhonemeEvent> ev;
  double t = 0.2;
  for (int w = 0; w < words; ++w) {
    if (coin(rng) < 2) {
      PhonemeEvent p;
      p.phoneme = coin(rng) < 8 ? Phoneme::Silence : Phoneme::Breath;
      p.start = MediaTime{t};
      t += 0.05 + dur(rng) * 2;
      p.end = MediaTime{t};
      ev.push_back(p);
    }
    const int n = len(rng);
    const bool destressed = coin(rng) < 3;
    for (int k = 0; k < n; ++k) {
      PhonemeEvent e;
      e.phoneme = static_cast<Phoneme>(phon(rng));
      if (is(e.phoneme, kVowel)) e.stress = static_cast<Stress>(coin(rng) % 3);
      e.start = MediaTime{t};
      t += dur(rng);
      e.end = MediaTime{t};
      e.word = static_cast<std::uint32_t>(w);
      e.word_first = k == 0;
      e.word_last = k == n - 1;
      e.destressed_word = destressed;
      ev.push_back(e);
    }
  }
  return ev;
}

}  // namespace jali::test
