#include "runtime/formats/textgrid_lexer.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "coarticulation/vocabulary/input_error.h"

namespace jali {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

// Spellings of non-finite values, recognised so that they are reported as "not a finite time"
// rather than silently read as commentary.
bool non_finite_value(std::string_view w, double& value) {
  if (w == "--undefined--") {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  double sign = 1.0;
  if (!w.empty() && (w[0] == '+' || w[0] == '-')) {
    if (w[0] == '-') sign = -1.0;
    w.remove_prefix(1);
  }
  if (equals_ignoring_case(w, "nan")) {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (equals_ignoring_case(w, "inf") || equals_ignoring_case(w, "infinity")) {
    value = sign * std::numeric_limits<double>::infinity();
    return true;
  }
  return false;
}

bool looks_numeric(std::string_view w) {
  std::size_t i = 0;
  if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
  if (i < w.size() && w[i] == '.') ++i;
  return i < w.size() && is_digit(w[i]);
}

}  // namespace

std::vector<TextGridToken> lex_textgrid(std::string_view text, const std::string& origin) {
  std::vector<TextGridToken> tokens;
  long line = 1;
  long first_multiline = 0;  // line where the first string that spans lines starts
  std::size_t i = 0;
  const std::size_t n = text.size();
  // Advances over one character, counting "\n", "\r\n" and "\r" as one line end each.
  auto step = [&]() {
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 >= n || text[i + 1] != '\n'))) ++line;
    ++i;
  };
  while (i < n) {
    const char c = text[i];
    if (is_space(c)) {
      step();
      continue;
    }
    if (c == '!') {  // comment to the end of the line
      while (i < n && text[i] != '\n' && text[i] != '\r') ++i;
      continue;
    }
    TextGridToken t;
    t.line = line;
    const std::size_t begin = i;
    if (c == '"') {
      t.kind = TextGridTokenKind::String;
      step();
      bool closed = false;
      while (i < n) {
        if (text[i] == '"') {
          if (i + 1 < n && text[i + 1] == '"') {
            t.value.push_back('"');
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        t.value.push_back(text[i]);
        step();
      }
      if (!closed) {
        // Praat strings may span lines, so a missing quote usually shows only at the end of
        // the file; the first string that spans lines is the likely culprit.
        const std::string hint =
            first_multiline > 0 && first_multiline != t.line
                ? " (the first string that spans lines starts at line " +
                      std::to_string(first_multiline) + ": is its closing quote missing?)"
                : std::string();
        throw InputError::at(origin, t.line,
                             "expected a closing '\"' for the string that starts here, found "
                             "end of file" + hint);
      }
      if (line != t.line && first_multiline == 0) first_multiline = t.line;
      t.raw = text.substr(begin, i - begin);
      tokens.push_back(std::move(t));
      continue;
    }
    // A bare word: up to white space or a quote; '=' is always a word of its own so that
    // "xmin=0" reads like "xmin = 0".
    if (c == '=') {
      ++i;
    } else {
      while (i < n && !is_space(text[i]) && text[i] != '"' && text[i] != '=') ++i;
    }
    t.raw = text.substr(begin, i - begin);
    const std::string_view w = t.raw;
    double v = 0.0;
    if (w.size() >= 2 && w.front() == '<' && w.back() == '>') {
      t.kind = TextGridTokenKind::Flag;
      t.value.assign(w.substr(1, w.size() - 2));
    } else if (non_finite_value(w, v)) {
      t.kind = TextGridTokenKind::Number;
      t.number = v;
    } else if (looks_numeric(w)) {
      std::string_view digits = w.front() == '+' ? w.substr(1) : w;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
      const bool whole = ec == std::errc() && end == digits.data() + digits.size();
      t.kind = whole ? TextGridTokenKind::Number : TextGridTokenKind::BadNumber;
      t.number = v;
    } else {
      t.kind = TextGridTokenKind::Word;
    }
    tokens.push_back(std::move(t));
  }
  TextGridToken end;
  end.kind = TextGridTokenKind::End;
  end.line = line;
  tokens.push_back(std::move(end));
  return tokens;
}

}  // namespace jali
