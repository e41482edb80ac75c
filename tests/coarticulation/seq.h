#pragma once
// Test helper: phoneme sequences spelled compactly.
//   Seq s;                         // time cursor at 0
//   s.at(2.49).word("w:0.05 1UX:0.29 t:0.18");   // Apple symbols, optional stress digit prefix,
//   s.pause(0.3).word("AX:0.1 v:0.08", true);   // ':seconds' duration (default 0.1), de-stressed
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme.h"

namespace jali::test {

struct Seq {
  std::vector<PhonemeEvent> events;
  double t = 0.0;
  std::uint32_t word_index = 0;

  Seq& at(double s) {
    t = s;
    return *this;
  }
  Seq& word(const std::string& spec, bool destressed = false) {
    std::istringstream in(spec);
    std::string tok;
    std::vector<PhonemeEvent> w;
    while (in >> tok) {
      double dur = 0.1;
      if (auto colon = tok.find(':'); colon != std::string::npos) {
        dur = std::stod(tok.substr(colon + 1));
        tok = tok.substr(0, colon);
      }
      Stress stress = Stress::None;
      if (!tok.empty() && tok[0] >= '0' && tok[0] <= '2') {
        stress = static_cast<Stress>(tok[0] - '0');
        tok = tok.substr(1);
      }
      auto p = from_apple(tok);
      if (!p) throw std::invalid_argument("Seq: unknown phoneme " + tok);
      PhonemeEvent e;
      e.phoneme = *p;
      e.stress = stress;
      e.start = MediaTime{t};
      e.end = MediaTime{t + dur};
      e.word = word_index;
      e.destressed_word = destressed;
      t += dur;
      w.push_back(e);
    }
    if (!w.empty()) {
      w.front().word_first = true;
      w.back().word_last = true;
    }
    events.insert(events.end(), w.begin(), w.end());
    ++word_index;
    return *this;
  }
  Seq& pause(double dur = 0.3, Phoneme p = Phoneme::Silence) {
    PhonemeEvent e;
    e.phoneme = p;
    e.start = MediaTime{t};
    e.end = MediaTime{t + dur};
    t += dur;
    events.push_back(e);
    return *this;
  }
};

}  // namespace jali::test
