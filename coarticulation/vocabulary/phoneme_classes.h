#pragma once
// Phoneme classes of the paper (Fig. 10 and §4.3; docs/model.md), as one constexpr table of
// bit flags indexed by Phoneme. A class query is a table look-up: cheap on the hot path.
#include <array>
#include <cstdint>

#include "phoneme.h"

namespace jali {

enum PhonemeClass : std::uint16_t {
  kVowel = 1 << 0,
  kBilabial = 1 << 1,      // m b p          — constraint 1: lips must close
  kLabiodental = 1 << 2,   // f v            — constraint 2: lower lip to upper teeth
  kSibilant = 1 << 3,      // s z J C S Z    — constraint 3: jaw narrows greatly
  kObstruent = 1 << 4,     // D T d t g k f v p b   (habits 6, 7)
  kNasal = 1 << 5,         // m n N          (habits 6, 7; constraint 4 exempts them)
  kPause = 1 << 6,         // % @            — convention 3
  kTongueOnly = 1 << 7,    // l n t d g k N  — habit 5
  kLipHeavy = 1 << 8,      // UW OW OY w S Z J C — habits 2-4
  kFricative = 1 << 9,     // s z f v S Z D T — §4.3 JA/LI candidates (HF intensity)
  kPlosive = 1 << 10,      // p b d t g k    — §4.3 JA/LI candidates (HF intensity)
};

namespace detail {
constexpr std::array<std::uint16_t, kPhonemeCount> make_phoneme_classes() {
  std::array<std::uint16_t, kPhonemeCount> c{};
  auto set = [&c](Phoneme p, std::uint16_t flags) { c[static_cast<int>(p)] |= flags; };
  using P = Phoneme;
  for (P v : {P::AE, P::EY, P::AO, P::AX, P::IY, P::EH, P::IH, P::AY, P::IX, P::AA, P::UW, P::UH,
              P::UX, P::OW, P::AW, P::OY, P::ER})
    set(v, kVowel);
  for (P p : {P::m, P::b, P::p}) set(p, kBilabial);
  for (P p : {P::f, P::v}) set(p, kLabiodental);
  for (P p : {P::s, P::z, P::J, P::C, P::S, P::Z}) set(p, kSibilant);
  for (P p : {P::D, P::T, P::d, P::t, P::g, P::k, P::f, P::v, P::p, P::b}) set(p, kObstruent);
  for (P p : {P::m, P::n, P::N}) set(p, kNasal);
  for (P p : {P::Silence, P::Breath}) set(p, kPause);
  for (P p : {P::l, P::n, P::t, P::d, P::g, P::k, P::N}) set(p, kTongueOnly);
  for (P p : {P::UW, P::OW, P::OY, P::w, P::S, P::Z, P::J, P::C}) set(p, kLipHeavy);
  for (P p : {P::s, P::z, P::f, P::v, P::S, P::Z, P::D, P::T}) set(p, kFricative);
  for (P p : {P::p, P::b, P::d, P::t, P::g, P::k}) set(p, kPlosive);
  return c;
}
}  // namespace detail

inline constexpr std::array<std::uint16_t, kPhonemeCount> kPhonemeClasses =
    detail::make_phoneme_classes();

constexpr bool is(Phoneme p, std::uint16_t classes) {
  return (kPhonemeClasses[static_cast<int>(p)] & classes) != 0;
}

}  // namespace jali
