#pragma once
// Reading what a test (or the code under test) wrote: a whole file, and text split into lines.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace jali::test {

// The bytes of `path`; empty when it cannot be read.
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace jali::test
