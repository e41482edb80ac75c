#pragma once
// Small helpers shared by the tests of runtime/formats: the bad inputs (tests/data/bad), the
// valid variants of one alignment (tests/formats/data), and corpus side files read
// independently of the code under test.
#include <sstream>
#include <string>
#include <vector>

#include "support/files.h"
#include "support/test_data.h"

namespace jali::test {

inline std::string bad(const std::string& name) { return test_data("bad/" + name); }
inline std::string variant(const std::string& name) { return test_data("../formats/data/" + name); }

// 1-based number of the first line of `path` (UTF-8) that contains `needle`, 0 if none.
inline long line_of(const std::string& path, const std::string& needle, int occurrence = 1) {
  std::istringstream in(read_file(path));
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find(needle) != std::string::npos && --occurrence == 0) return n;
  }
  return 0;
}

// One row of a corpus NAME.native.tsv: start_s end_s phone native boundary_source.
struct NativeRow {
  std::string start, end, phone;
};

inline std::vector<NativeRow> native_rows(const std::string& name) {
  std::istringstream in(read_file(corpus(name + ".native.tsv")));
  std::string line;
  std::vector<NativeRow> rows;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string field;
    std::istringstream fields(line);
    while (std::getline(fields, field, '\t')) f.push_back(field);
    if (f.size() >= 3) rows.push_back({f[0], f[1], f[2]});
  }
  return rows;
}

// The words of a corpus transcript NAME.txt, lowercased, punctuation removed.
inline std::vector<std::string> transcript_words(const std::string& name) {
  std::istringstream in(read_file(corpus(name + ".txt")));
  std::vector<std::string> words;
  std::string w;
  while (in >> w) {
    std::string clean;
    for (char c : w) {
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
      if ((c >= 'a' && c <= 'z') || c == '\'') clean.push_back(c);
    }
    if (!clean.empty()) words.push_back(clean);
  }
  return words;
}

}  // namespace jali::test
