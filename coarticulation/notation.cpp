#include "coarticulation/notation.h"

#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "arpabet_tsv.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/table_text.h"
#include "espeak_tsv.h"
#include "ipa_tsv.h"

namespace jali {

namespace {

// Table 4 symbols in enum order (plus ER after the Table 4 vowels, % and @ last).
constexpr std::array<std::string_view, kPhonemeCount> kAppleSymbols = {
    "AE", "EY", "AO", "AX", "IY", "EH", "IH", "AY", "IX", "AA", "UW", "UH", "UX", "OW", "AW",
    "OY", "ER", "b",  "C",  "d",  "D",  "f",  "g",  "h",  "J",  "k",  "l",  "m",  "n",  "N",
    "p",  "r",  "s",  "S",  "t",  "T",  "v",  "w",  "y",  "z",  "Z",  "%",  "@"};

// The embedded tables are part of the build: an error in one is a bug, reported loudly once.
[[noreturn]] void table_bug(std::string_view table, std::size_t line, std::string_view what) {
  throw std::logic_error("coarticulation/data/" + std::string(table) + ":" + std::to_string(line) +
                         ": " + std::string(what));
}

// Reads "AX" or "AX n" (fields from index `first`) into a spelling.
PhonemeSpelling read_items(std::string_view table, const detail::TableLine& l, std::size_t first) {
  PhonemeSpelling s;
  if (l.fields.size() <= first) table_bug(table, l.number, "missing phoneme column");
  if (l.fields.size() > first + 2) table_bug(table, l.number, "more than two phonemes");
  for (std::size_t i = first; i < l.fields.size(); ++i) {
    auto p = from_apple(l.fields[i]);
    if (!p) table_bug(table, l.number, "unknown phoneme '" + std::string(l.fields[i]) + "'");
    s.items[static_cast<std::size_t>(s.count++)] = {*p, Stress::None};
  }
  return s;
}

// Puts `stress` on the first vowel among the items (a stress mark belongs to a syllable).
PhonemeSpelling with_stress(PhonemeSpelling s, Stress stress) {
  for (int i = 0; i < s.count; ++i) {
    if (is(s.items[static_cast<std::size_t>(i)].phoneme, kVowel)) {
      s.items[static_cast<std::size_t>(i)].stress = stress;
      break;
    }
  }
  return s;
}

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return u;
}

// ---- ARPAbet ----------------------------------------------------------------------------

enum class ArpaKind { Vowel, Vowel0, Vowel1, Vowel2, Consonant, Pause };

struct ArpaRow {
  ArpaKind kind;
  PhonemeSpelling spelling;
};

struct ArpaTables {
  std::unordered_map<std::string, std::vector<ArpaRow>> read;  // uppercase label -> rows
  std::array<std::string, kPhonemeCount> write;                // phoneme -> label (no digit)
};

const ArpaTables& arpa() {
  static const ArpaTables t = [] {
    ArpaTables t;
    constexpr std::string_view name = "arpabet.tsv";
    for (const auto& l : detail::split_table(embedded::arpabet_tsv)) {
      if (l.fields.size() < 3) table_bug(name, l.number, "expected: label kind phoneme(s)");
      std::string_view label = l.fields[0] == "\"\"" ? std::string_view{} : l.fields[0];
      std::string_view kind = l.fields[1];
      PhonemeSpelling s = read_items(name, l, 2);
      if (kind == "write") {
        if (s.count != 1) table_bug(name, l.number, "a write row names one phoneme");
        auto& w = t.write[static_cast<std::size_t>(s.items[0].phoneme)];
        if (w.empty()) w = std::string(label);
        continue;
      }
      ArpaKind k;
      if (kind == "vowel") k = ArpaKind::Vowel;
      else if (kind == "vowel0") k = ArpaKind::Vowel0;
      else if (kind == "vowel1") k = ArpaKind::Vowel1;
      else if (kind == "vowel2") k = ArpaKind::Vowel2;
      else if (kind == "cons") k = ArpaKind::Consonant;
      else if (kind == "pause") k = ArpaKind::Pause;
      else table_bug(name, l.number, "unknown kind '" + std::string(kind) + "'");
      t.read[upper(label)].push_back({k, s});
      if (s.count == 1) {
        auto& w = t.write[static_cast<std::size_t>(s.items[0].phoneme)];
        if (w.empty()) w = std::string(label);
      }
    }
    return t;
  }();
  return t;
}

// ---- IPA and espeak: label -> spelling, stress from a prefix mark ------------------------

using SpellingMap = std::unordered_map<std::string, PhonemeSpelling>;

SpellingMap read_spelling_table(std::string_view name, std::string_view text) {
  SpellingMap m;
  for (const auto& l : detail::split_table(text)) {
    if (!m.emplace(std::string(l.fields[0]), read_items(name, l, 1)).second)
      table_bug(name, l.number, "duplicate label '" + std::string(l.fields[0]) + "'");
  }
  return m;
}

const SpellingMap& ipa() {
  static const SpellingMap m = read_spelling_table("ipa.tsv", embedded::ipa_tsv);
  return m;
}

const SpellingMap& espeak() {
  static const SpellingMap m = read_spelling_table("espeak.tsv", embedded::espeak_tsv);
  return m;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// IPA modifiers that change no viseme (see data/ipa.tsv), as UTF-8.
constexpr std::array<std::string_view, 11> kIpaModifiers = {
    "\u02B0",  // ʰ aspiration
    "\u02B2",  // ʲ palatalisation
    "\u02B7",  // ʷ labialisation
    "\u02D0",  // ː length
    "\u02D1",  // ˑ half-length
    "\u032A",  // ̪ dental
    "\u0303",  // ̃ nasalised
    "\u031A",  // ̚ unreleased
    "\u0361",  // ͡ tie bar above
    "\u035C",  // ͜ tie bar below
    "\u203F",  // ‿ undertie
};
constexpr std::array<std::string_view, 2> kIpaSyllabic = {"\u0329", "\u030D"};

// Removes every occurrence of any of `marks` from `s`; returns whether one was found.
template <std::size_t N>
bool strip(std::string& s, const std::array<std::string_view, N>& marks) {
  bool found = false;
  for (std::string_view m : marks) {
    for (std::size_t at = s.find(m); at != std::string::npos; at = s.find(m)) {
      s.erase(at, m.size());
      found = true;
    }
  }
  return found;
}

}  // namespace

std::optional<Phoneme> from_apple(std::string_view symbol) {
  for (int i = 0; i < kPhonemeCount; ++i)
    if (kAppleSymbols[static_cast<std::size_t>(i)] == symbol) return static_cast<Phoneme>(i);
  return std::nullopt;
}

std::string_view apple_symbol(Phoneme p) {
  const auto i = static_cast<std::size_t>(p);
  return i < kAppleSymbols.size() ? kAppleSymbols[i] : std::string_view{"?"};
}

std::optional<PhonemeSpelling> from_arpabet(std::string_view label) {
  std::string key = upper(label);
  int digit = -1;
  if (!key.empty() && key.back() >= '0' && key.back() <= '9') {
    digit = key.back() - '0';
    key.pop_back();
    if (digit > 2 || key.empty()) return std::nullopt;
  }
  const auto& t = arpa();
  auto it = t.read.find(key);
  if (it == t.read.end()) return std::nullopt;
  const int d = digit < 0 ? 0 : digit;  // a vowel without digit is unstressed
  for (const ArpaRow& row : it->second) {
    switch (row.kind) {
      case ArpaKind::Consonant:
      case ArpaKind::Pause:
        if (digit >= 0) return std::nullopt;  // "B1", "sil0": not a label any aligner writes
        return row.spelling;
      case ArpaKind::Vowel:
        return with_stress(row.spelling, static_cast<Stress>(d));
      case ArpaKind::Vowel0:
      case ArpaKind::Vowel1:
      case ArpaKind::Vowel2:
        if (static_cast<int>(row.kind) - static_cast<int>(ArpaKind::Vowel0) == d)
          return with_stress(row.spelling, static_cast<Stress>(d));
        break;
    }
  }
  return std::nullopt;
}

std::string to_arpabet(StressedPhoneme p) {
  const auto i = static_cast<std::size_t>(p.phoneme);
  if (i >= static_cast<std::size_t>(kPhonemeCount)) return "sil";
  std::string label = arpa().write[i];
  if (is(p.phoneme, kVowel)) {
    const int d = static_cast<int>(p.stress);
    label.push_back(static_cast<char>('0' + (d >= 0 && d <= 2 ? d : 0)));
  }
  return label;
}

std::optional<PhonemeSpelling> from_ipa(std::string_view label) {
  Stress stress = Stress::None;
  if (starts_with(label, "\u02C8")) {  // ˈ
    stress = Stress::Primary;
    label.remove_prefix(2);
  } else if (starts_with(label, "\u02CC")) {  // ˌ
    stress = Stress::Secondary;
    label.remove_prefix(2);
  }
  if (label.empty()) return std::nullopt;
  const auto& m = ipa();
  if (auto it = m.find(std::string(label)); it != m.end()) return with_stress(it->second, stress);

  std::string base(label);
  const bool syllabic = strip(base, kIpaSyllabic);
  strip(base, kIpaModifiers);
  auto it = m.find(base);
  if (it == m.end()) return std::nullopt;
  PhonemeSpelling s = it->second;
  if (syllabic) {
    if (s.count != 1 || is(s.items[0].phoneme, kVowel)) return std::nullopt;
    if (s.items[0].phoneme == Phoneme::r) {
      s.items[0].phoneme = Phoneme::ER;  // ɹ̩: the r-coloured vowel itself
    } else {
      s.items[1] = s.items[0];
      s.items[0] = {Phoneme::AX, Stress::None};
      s.count = 2;
    }
  }
  return with_stress(s, stress);
}

std::optional<PhonemeSpelling> from_espeak(std::string_view mnemonic) {
  Stress stress = Stress::None;
  if (!mnemonic.empty()) {
    switch (mnemonic.front()) {
      case '\'': stress = Stress::Primary; mnemonic.remove_prefix(1); break;
      case ',': stress = Stress::Secondary; mnemonic.remove_prefix(1); break;
      case '%':
      case '=': mnemonic.remove_prefix(1); break;
      default: break;
    }
  }
  if (mnemonic.empty()) return std::nullopt;
  const auto& m = espeak();
  auto it = m.find(std::string(mnemonic));
  if (it == m.end()) return std::nullopt;
  return with_stress(it->second, stress);
}

}  // namespace jali
