#include "coarticulation/vocabulary/aligned_speech.h"

namespace jali {

namespace {
// ASCII punctuation and white space, except the apostrophe ("don't", "'tis").
bool is_edge_punctuation(char c) {
  const auto u = static_cast<unsigned char>(c);
  const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  return u < 0x80 && !alnum && c != '\'';
}
}  // namespace

std::string word_key(std::string_view word) {
  while (!word.empty() && is_edge_punctuation(word.front()))
    word.remove_prefix(1);
  while (!word.empty() && is_edge_punctuation(word.back()))
    word.remove_suffix(1);
  std::string key(word);
  for (char& c : key)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return key;
}

bool is_pause_label(std::string_view label) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!label.empty() && blank(label.front())) label.remove_prefix(1);
  while (!label.empty() && blank(label.back())) label.remove_suffix(1);
  std::string l(label);
  for (char& c : l)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return l.empty() || l == "sil" || l == "sp" || l == "spn";
}

}  // namespace jali
