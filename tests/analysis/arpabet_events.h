#pragma once
// Test-only: phoneme events from the corpus' *.native.tsv (ARPAbet with CMUdict stress
// digits; empty phone = silence), mapped to the internal inventory as docs/model.md do
// (AH0 → AX, AH1/AH2 → UX). Words are not needed by the JA/LI tests and are left unset.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/corpus_readers.h"
#include "coarticulation/vocabulary/phoneme.h"

namespace jali::test {

inline PhonemeEvent arpabet_event(const NativeSegment& s) {
  using P = Phoneme;
  static const std::map<std::string, P> table = {
      {"AA", P::AA}, {"AE", P::AE}, {"AO", P::AO}, {"AW", P::AW}, {"AY", P::AY}, {"EH", P::EH},
      {"ER", P::ER}, {"EY", P::EY}, {"IH", P::IH}, {"IY", P::IY}, {"OW", P::OW}, {"OY", P::OY},
      {"UH", P::UH}, {"UW", P::UW}, {"B", P::b},   {"CH", P::C},  {"D", P::d},   {"DH", P::D},
      {"F", P::f},   {"G", P::g},   {"HH", P::h},  {"JH", P::J},  {"K", P::k},   {"L", P::l},
      {"M", P::m},   {"N", P::n},   {"NG", P::N},  {"P", P::p},   {"R", P::r},   {"S", P::s},
      {"SH", P::S},  {"T", P::t},   {"TH", P::T},  {"V", P::v},   {"W", P::w},   {"Y", P::y},
      {"Z", P::z},   {"ZH", P::Z}};
  PhonemeEvent e;
  e.start = MediaTime(s.start);
  e.end = MediaTime(s.end);
  if (s.phone.empty()) return e;  // silence
  std::string base = s.phone;
  int stress = -1;
  if (!base.empty() && base.back() >= '0' && base.back() <= '2') {
    stress = base.back() - '0';
    base.pop_back();
  }
  if (base == "AH") {
    e.phoneme = stress == 0 ? P::AX : P::UX;
  } else {
    const auto it = table.find(base);
    if (it == table.end()) throw std::runtime_error("unknown ARPAbet phone '" + s.phone + "'");
    e.phoneme = it->second;
  }
  if (stress > 0) e.stress = stress == 1 ? Stress::Primary : Stress::Secondary;
  return e;
}

inline std::vector<PhonemeEvent> read_native_events(const std::string& path) {
  std::vector<PhonemeEvent> out;
  for (const auto& s : read_native_tsv(path)) out.push_back(arpabet_event(s));
  return out;
}

}  // namespace jali::test
