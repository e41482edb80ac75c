#include "net/retarget_map.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "coarticulation/vocabulary/input_error.h"

namespace jali::net {
namespace {

bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '-';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

int source_index(std::string_view name) {
  for (int v = 0; v < kVisemeCount; ++v)
    if (kVisemeNames[v] == name) return v;
  if (name == "JA") return kInputJa;
  if (name == "LI") return kInputLi;
  if (name == "jaw") return kInputJaw;
  return -1;
}

// Tokenizer over one expression: numbers, names, + - *.
struct Lexer {
  std::string_view s;
  std::size_t pos = 0;
  void skip() {
    while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
  }
  bool at_end() {
    skip();
    return pos >= s.size();
  }
  char peek() {
    skip();
    return pos < s.size() ? s[pos] : '\0';
  }
  bool number(float& out) {
    skip();
    const char* b = s.data() + pos;
    const char* e = s.data() + s.size();
    if (b == e || !(std::isdigit(static_cast<unsigned char>(*b)) || *b == '.')) return false;
    const auto [ptr, ec] = std::from_chars(b, e, out);
    if (ec != std::errc() || !std::isfinite(out)) return false;
    pos += static_cast<std::size_t>(ptr - b);
    return true;
  }
  std::string_view name() {
    skip();
    const std::size_t b = pos;
    while (pos < s.size() && is_name_char(s[pos])) ++pos;
    return s.substr(b, pos - b);
  }
};

}  // namespace

RetargetMap RetargetMap::parse(std::string_view text, const std::string& file) {
  RetargetMap map;
  std::vector<Eigen::Matrix<float, 1, kRetargetInputs>> rows;
  long line_no = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    auto error = [&](const std::string& what) { return InputError::at(file, line_no, what); };
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) throw error("expected '<channel> = <terms>'");
    const std::string_view name = trim(line.substr(0, eq));
    if (name.empty() || name.size() > kMaxChannelName ||
        !std::all_of(name.begin(), name.end(), is_name_char))
      throw error("expected a channel name of 1-63 letters, digits, '_', '.' or '-', found '" +
                  std::string(name) + "'");
    if (std::find(map.names_.begin(), map.names_.end(), name) != map.names_.end())
      throw error("channel '" + std::string(name) + "' is defined twice");

    Eigen::Matrix<float, 1, kRetargetInputs> row = Eigen::Matrix<float, 1, kRetargetInputs>::Zero();
    Lexer lex{line.substr(eq + 1)};
    if (lex.at_end()) throw error("expected at least one term after '='");
    bool first = true;
    while (!lex.at_end()) {
      float sign = 1.0f;
      const char c = lex.peek();
      if (c == '+' || c == '-') {
        sign = c == '-' ? -1.0f : 1.0f;
        ++lex.pos;
      } else if (!first) {
        throw error("expected '+' or '-' between terms, found '" + std::string(1, c) + "'");
      }
      first = false;
      float weight = 1.0f;
      int source = -1;
      if (lex.number(weight)) {
        if (lex.peek() == '*') {
          ++lex.pos;
        } else {
          source = kInputOne;  // a bare number: constant term
        }
      }
      if (source < 0) {
        const std::string_view src = lex.name();
        if (src.empty())
          throw error("expected a number or a source name (a viseme, JA, LI or jaw)");
        source = source_index(src);
        if (source < 0)
          throw error("unknown source '" + std::string(src) +
                      "' (expected a viseme name from Ah ... GK, JA, LI, jaw or a number)");
      }
      row(source) += sign * weight;
    }
    map.names_.emplace_back(name);
    rows.push_back(row);
    if (end == text.size()) break;
  }
  if (map.names_.empty()) throw InputError::at(file, 0, "expected at least one channel line");
  map.m_.resize(static_cast<Eigen::Index>(rows.size()), kRetargetInputs);
  for (std::size_t r = 0; r < rows.size(); ++r) map.m_.row(static_cast<Eigen::Index>(r)) = rows[r];
  return map;
}

RetargetMap RetargetMap::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::at(path, 0, "cannot open the map file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

Retargeter::Retargeter(RetargetMap map)
    : map_(std::move(map)), x_(Eigen::Matrix<float, kRetargetInputs, 1>::Zero()),
      y_(static_cast<Eigen::Index>(map_.channels())) {
  y_.setZero();
}

std::span<const float> Retargeter::apply(const Frame& frame) noexcept {
  for (int v = 0; v < kVisemeCount; ++v) x_(v) = frame.visemes[static_cast<std::size_t>(v)];
  x_(kInputJa) = frame.ja;
  x_(kInputLi) = frame.li;
  x_(kInputJaw) = frame.jaw;
  x_(kInputOne) = 1.0f;
  y_.noalias() = map_.matrix() * x_;  // into preallocated y_: no temporary
  y_ = y_.cwiseMax(0.0f).cwiseMin(1.0f);
  return {y_.data(), static_cast<std::size_t>(y_.size())};
}

}  // namespace jali::net
