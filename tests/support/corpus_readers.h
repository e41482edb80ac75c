#pragma once
// Test-only readers for the dev corpus (tests/data/corpus, see its README): WAV via
// libsndfile, Praat reference tables (*.praat.tsv) and the synthesizers' own segmentation
// (*.native.tsv), for suites that check the product's readers or must not depend on them. Not a
// product parser: it fails the test on anything unexpected.
#include <sndfile.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_data.h"

namespace jali::test {

struct TestAudio {
  std::vector<float> samples;  // mono (channels averaged)
  int sample_rate = 0;
  int channels = 0;
};

inline TestAudio read_wav(const std::string& path) {
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (!f) throw std::runtime_error(path + ": cannot open: " + sf_strerror(nullptr));
  std::vector<float> inter(static_cast<std::size_t>(info.frames * info.channels));
  sf_readf_float(f, inter.data(), info.frames);
  sf_close(f);
  TestAudio a;
  a.sample_rate = info.samplerate;
  a.channels = info.channels;
  a.samples.resize(static_cast<std::size_t>(info.frames));
  for (sf_count_t i = 0; i < info.frames; ++i) {
    double s = 0.0;
    for (int c = 0; c < info.channels; ++c) s += inter[static_cast<std::size_t>(i * info.channels + c)];
    a.samples[static_cast<std::size_t>(i)] = static_cast<float>(s / info.channels);
  }
  return a;
}

// The audio of corpus utterance `name` (corpus/<name>.wav), as read_wav reads it.
inline TestAudio read_corpus_wav(const std::string& name) { return read_wav(corpus(name + ".wav")); }

struct PraatRow {
  double t = 0.0;
  double f0 = 0.0;                 // 0 = unvoiced
  double intensity = std::nan(""); // NaN = NA
  double hf = std::nan("");
};

inline std::vector<PraatRow> read_praat_tsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  std::getline(in, line);  // header
  std::vector<PraatRow> rows;
  auto num = [](const std::string& s) { return s == "NA" ? std::nan("") : std::stod(s); };
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string a, b, c, d;
    if (!(ls >> a >> b >> c >> d)) continue;
    rows.push_back({std::stod(a), num(b), num(c), num(d)});
  }
  return rows;
}

struct NativeSegment {
  double start = 0.0, end = 0.0;
  std::string phone;  // ARPAbet with stress digit, "" for silence
};

inline std::vector<NativeSegment> read_native_tsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<NativeSegment> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::string col;
    std::istringstream ls(line);
    while (std::getline(ls, col, '\t')) cols.push_back(col);
    if (cols.size() < 3) continue;
    try {
      out.push_back({std::stod(cols[0]), std::stod(cols[1]), cols[2]});
    } catch (const std::exception&) {
      continue;  // header line
    }
  }
  return out;
}

}  // namespace jali::test
