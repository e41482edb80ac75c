#pragma once
// The phoneme inventory: the paper's Table 4 (Apple notation, 40 phonemes + % silence,
// @ breath), plus ER, the r-coloured vowel that ARPAbet/CMUdict and IPA have and Table 4
// lacks (needed for lossless conversion; it maps to the Eu viseme, docs/model.md).
#include <cstdint>
#include <string_view>

#include "media_time.h"

namespace jali {

// Enumerators are spelled as in Table 4 (case matters: d = "din", D = "them").
enum class Phoneme : std::uint8_t {
  // vowels
  AE, EY, AO, AX, IY, EH, IH, AY, IX, AA, UW, UH, UX, OW, AW, OY, ER,
  // consonants
  b, C, d, D, f, g, h, J, k, l, m, n, N, p, r, s, S, t, T, v, w, y, z, Z,
  // pauses
  Silence,  // %
  Breath,   // @
  Count
};
inline constexpr int kPhonemeCount = static_cast<int>(Phoneme::Count);

// Lexical stress as CMUdict writes it: 0 none, 1 primary, 2 secondary.
enum class Stress : std::uint8_t { None = 0, Primary = 1, Secondary = 2 };

// One aligned phoneme, as every phoneme source delivers it (TextGrid, JSON lines, OSC,
// TTS, recognizer). Times are media time of the stream the phoneme belongs to.
struct PhonemeEvent {
  static constexpr std::uint32_t kNoWord = 0xFFFFFFFFu;

  Phoneme phoneme = Phoneme::Silence;
  Stress stress = Stress::None;
  MediaTime start;
  MediaTime end;
  std::uint32_t word = kNoWord;  // index of the word in the stream; kNoWord for pauses
  bool word_first = false;       // first phoneme of its word
  bool word_last = false;        // last phoneme of its word (habit 8 looks back here)
  bool destressed_word = false;  // the word is a de-stressed function word (convention 2)
  // false: the source knows no lexical stress (the phone recognizer), so `stress` None says
  // nothing about the vowel; the JA/LI estimator then measures every vowel (docs/analysis.md).
  bool stress_known = true;
};

}  // namespace jali
