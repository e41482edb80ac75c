#include "coarticulation/stated_stress.h"

#include <array>
#include <cstring>

#include "coarticulation/vocabulary/phoneme_classes.h"

namespace jali {

namespace {
int first_vowel(const PhonemeSpelling& spelling) noexcept {
  for (int i = 0; i < spelling.count; ++i)
    if (is(spelling.items[static_cast<std::size_t>(i)].phoneme, kVowel)) return i;
  return -1;
}
}  // namespace

Stress spelled_stress(const PhonemeSpelling& spelling) noexcept {
  const int v = first_vowel(spelling);
  return v < 0 ? Stress::None : spelling.items[static_cast<std::size_t>(v)].stress;
}

bool label_marks_stress(LabelNotation n, std::string_view label) noexcept {
  if (label.empty()) return false;
  switch (n) {
    case LabelNotation::Arpabet: return label.back() >= '0' && label.back() <= '9';
    case LabelNotation::Ipa: return label.rfind("\u02C8", 0) == 0 || label.rfind("\u02CC", 0) == 0;
    case LabelNotation::Espeak: return label.front() == '\'' || label.front() == ',';
    case LabelNotation::Apple: return label.front() >= '0' && label.front() <= '9';
  }
  return false;
}

StatedStress apply_stated_stress(LabelNotation notation, std::string_view label, Stress stated,
                                 PhonemeSpelling& spelling) {
  const int vowel = first_vowel(spelling);
  if (vowel < 0) return stated == Stress::None ? StatedStress::Applied : StatedStress::NotAVowel;

  const bool marked = label_marks_stress(notation, label);
  if (notation == LabelNotation::Arpabet && !marked) {
    // Spelled again with the digit, in a buffer of our own (no allocation on the OSC thread);
    // no ARPAbet label comes near its size.
    std::array<char, 32> buf{};
    if (label.size() + 1 > buf.size()) return StatedStress::NoSuchPhoneme;
    std::memcpy(buf.data(), label.data(), label.size());
    buf[label.size()] = static_cast<char>('0' + static_cast<int>(stated));
    const std::optional<PhonemeSpelling> with_digit = from_arpabet(std::string_view(buf.data(), label.size() + 1));
    if (!with_digit) return StatedStress::NoSuchPhoneme;
    spelling = *with_digit;
    return StatedStress::Applied;
  }
  StressedPhoneme& v = spelling.items[static_cast<std::size_t>(vowel)];
  if (marked && v.stress != stated) return StatedStress::ContradictsLabel;
  v.stress = stated;
  return StatedStress::Applied;
}

}  // namespace jali
