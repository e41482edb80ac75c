#pragma once
// Paths to the test data (tests/data, JALI_TEST_DATA) and to files of the source tree that tests
// hold to their word (README, docs, scripts).
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace jali::test {

// tests/data/<relative>.
inline std::string test_data(const std::string& relative) { return std::string(JALI_TEST_DATA) + "/" + relative; }

// The dev corpus, tests/data/corpus (its README): corpus("espeak_bilabial.wav").
inline std::string corpus_dir() { return test_data("corpus"); }
inline std::string corpus(const std::string& name) { return corpus_dir() + "/" + name; }

// The corpus utterances (the names of its WAV files without ".wav"), sorted.
inline std::vector<std::string> corpus_names() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(corpus_dir()))
    if (e.path().extension() == ".wav") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A file of the source tree: source_file("docs/render.md").
inline std::string source_file(const std::string& relative) { return test_data("../../" + relative); }

}  // namespace jali::test
