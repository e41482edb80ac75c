#pragma once
// Shared by the speech tests: the dev corpus utterances with TextGrid ground truth, read with
// the project's own readers, and the boundary-error measure of the corpus tool ps_eval.py
// (every phone start, except starts made by splitting one synthesizer phone, plus the last
// phone's end).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/corpus_utterance.h"
#include "support/test_data.h"

namespace jali::test {

struct CorpusUtterance {
  std::string name;  // e.g. "espeak_bilabial"
  AudioClip clip;
  AlignedSpeech truth;
  std::set<long> split_starts_us;  // starts (µs) of intervals split from one synthesizer phone
  bool synthetic() const { return name.rfind("human", 0) != 0; }
};

inline long to_us(double s) { return std::lround(s * 1e6); }

inline std::vector<CorpusUtterance> load_corpus() {
  std::vector<CorpusUtterance> out;
  for (const auto& n : corpus_names()) {
    if (!std::filesystem::exists(corpus(n + ".TextGrid"))) continue;
    Utterance loaded = load_utterance(n);
    CorpusUtterance u;
    u.name = n;
    u.clip = std::move(loaded.clip);
    u.truth = std::move(loaded.speech);
    std::ifstream tsv(corpus(n + ".native.tsv"));
    std::string line;
    std::getline(tsv, line);  // header
    while (std::getline(tsv, line)) {
      std::istringstream row(line);
      std::string start, end, phone, native, source;
      std::getline(row, start, '\t');
      std::getline(row, end, '\t');
      std::getline(row, phone, '\t');
      std::getline(row, native, '\t');
      std::getline(row, source, '\t');
      if (source == "split") u.split_starts_us.insert(to_us(std::stod(start)));
    }
    out.push_back(std::move(u));
  }
  return out;
}

inline bool is_pause(const PhonemeEvent& e) {
  return e.phoneme == Phoneme::Silence || e.phoneme == Phoneme::Breath;
}

inline std::vector<PhonemeEvent> spoken(const AlignedSpeech& s) {
  std::vector<PhonemeEvent> out;
  for (const auto& e : s.phonemes)
    if (!is_pause(e)) out.push_back(e);
  return out;
}

// Signed boundary errors (hyp - truth, ms). `hyp` must hold the same spoken phonemes.
inline std::vector<double> boundary_errors_ms(const CorpusUtterance& u, const AlignedSpeech& hyp) {
  const auto t = spoken(u.truth);
  const auto h = spoken(hyp);
  std::vector<double> errs;
  for (std::size_t i = 0; i < t.size() && i < h.size(); ++i) {
    if (u.split_starts_us.count(to_us(t[i].start.seconds)) != 0) continue;
    errs.push_back(1000.0 * (h[i].start.seconds - t[i].start.seconds));
  }
  if (!t.empty() && !h.empty()) errs.push_back(1000.0 * (h.back().end.seconds - t.back().end.seconds));
  return errs;
}

}  // namespace jali::test
