#pragma once
// Phoneme notations <-> our inventory (Apple notation, paper Table 4, plus ER; docs/model.md).
// The mapping tables are data (data/arpabet.tsv, data/ipa.tsv, data/espeak.tsv), embedded at
// build time and parsed once at first use (thread-safe static initialisation). Call these when
// reading phoneme files or TTS output, not on a real-time thread: the first call allocates.
//
// Unknown label -> std::nullopt. Callers report it (file, place, label); nothing is ever mapped
// to a default phoneme silently.
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "coarticulation/vocabulary/phoneme.h"

namespace jali {

struct StressedPhoneme {
  Phoneme phoneme = Phoneme::Silence;
  Stress stress = Stress::None;
  friend bool operator==(const StressedPhoneme&, const StressedPhoneme&) = default;
};

// One label may spell up to two of our phonemes (e.g. IPA syllabic n̩ -> AX n, espeak A@ -> AA r).
// A stress mark on the label goes to the first vowel among the items.
struct PhonemeSpelling {
  std::array<StressedPhoneme, 2> items{};
  int count = 0;
};

// ARPAbet as CMUdict and MFA english_us_arpa write it: "AH0", "er1", "HH". Case-insensitive.
// AH0 -> AX, AH1/AH2 -> UX (with stress), ER -> ER, HH -> h; a vowel without digit is stress 0;
// a digit on a consonant, or a digit other than 0/1/2, is unknown. "sil", "sp", "spn", "" -> %.
std::optional<PhonemeSpelling> from_arpabet(std::string_view label);

// IPA phone labels (UTF-8) of Montreal Forced Aligner's english_mfa / english_us_mfa models and
// plain IPA: "ɑ", "tʃ", "aj", "n̩" (-> AX n), with an optional leading ˈ / ˌ stress mark.
// Modifiers that change no viseme (ʰ ʲ ʷ ː ...) are taken off; see data/ipa.tsv.
std::optional<PhonemeSpelling> from_ipa(std::string_view label);

// espeak-ng phoneme mnemonics of the en-us voice ("aI", "tS", "3:"), with an optional leading
// stress mark ' (primary) or , (secondary); % and = (unstressed marks) are accepted too.
std::optional<PhonemeSpelling> from_espeak(std::string_view mnemonic);

// Table 4 symbols ("AE", "C", "N", ...), "%" silence, "@" breath, plus our "ER". Case-sensitive
// (d is "din", D is "them").
std::optional<Phoneme> from_apple(std::string_view symbol);
std::string_view apple_symbol(Phoneme p);

// CMUdict label for a phoneme: the lossless inverse of from_arpabet for every CMUdict symbol and
// stress digit. Vowels always carry a digit; consonants never do. Phonemes without a CMUdict
// symbol get the nearest one (IX -> IH, breath -> "sil"); see data/arpabet.tsv.
std::string to_arpabet(StressedPhoneme p);

}  // namespace jali
