#pragma once
// A lexical stress stated beside a phoneme label — the "stress" field of a JSON-lines event
// (docs/phoneme-events.md), the stress argument of an OSC /jali/phoneme (docs/protocol.md) — and
// what it does to the label's spelling. One rule for every input, so the same event means the
// same phoneme whichever way it arrives:
//   * a label without a vowel (a consonant, a pause) takes stress 0 only;
//   * a label that marks stress itself (ARPAbet digit "AH1", IPA ˈ / ˌ, espeak ' / ,, Apple
//     leading digit "1UX") must agree with the stated stress;
//   * an ARPAbet vowel without a digit is spelled again with the stated digit, because in
//     ARPAbet the digit can change the phoneme (AH0 is the schwa AX, AH1 the strut UX);
//   * otherwise the label's first vowel takes the stated stress.
// Pure and allocation-free (it may call the notation tables, which allocate once at their
// first use: notation.h), so the OSC listener thread can use it.
#include <string_view>

#include "coarticulation/notation.h"

namespace jali {

enum class LabelNotation : std::uint8_t { Arpabet, Ipa, Espeak, Apple };

enum class StatedStress : std::uint8_t {
  Applied,           // `spelling` now carries the stated stress
  NotAVowel,         // stress 1 or 2 on a label without a vowel (spelling unchanged)
  ContradictsLabel,  // the label's own mark says otherwise (spelling unchanged: the label's stress)
  NoSuchPhoneme,     // ARPAbet: the label with the stated digit spells no phoneme
};

// The stress of the spelling's first vowel; None when it has no vowel.
Stress spelled_stress(const PhonemeSpelling& spelling) noexcept;

// Whether `label` itself marks stress in notation `n`.
bool label_marks_stress(LabelNotation n, std::string_view label) noexcept;

// Applies `stated` to `spelling`, the spelling of `label` in `notation`, by the rule above.
StatedStress apply_stated_stress(LabelNotation notation, std::string_view label, Stress stated,
                                 PhonemeSpelling& spelling);

}  // namespace jali
