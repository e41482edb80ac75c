#include "coarticulation/viseme_table.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/table_text.h"
#include "viseme_parts_tsv.h"
#include "visemes_tsv.h"

namespace jali {

std::optional<Viseme> viseme_from_name(std::string_view name) {
  for (int i = 0; i < kVisemeCount; ++i)
    if (kVisemeNames[static_cast<std::size_t>(i)] == name) return static_cast<Viseme>(i);
  return std::nullopt;
}

struct VisemeTableReader {
  VisemeTable table;
  std::array<bool, kPhonemeCount> mapped{};
  std::array<bool, kVisemeCount> parted{};

  [[noreturn]] static void fail(std::string_view origin, std::size_t line, const std::string& what) {
    throw std::invalid_argument(std::string(origin) + ":" + std::to_string(line) + ": " + what);
  }

  static float number(std::string_view origin, std::size_t line, std::string_view field,
                      const char* what) {
    std::string s(field);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || errno != 0 || !std::isfinite(v))
      fail(origin, line, std::string("expected a number for ") + what + ", got '" + s + "'");
    if (v < 0.0 || v > 1.0)
      fail(origin, line, std::string(what) + " must be in 0..1, got " + s);
    return static_cast<float>(v);
  }

  void read(std::string_view text, std::string_view origin, bool allow_parts) {
    for (const auto& l : detail::split_table(text)) {
      const std::string first(l.fields[0]);
      if (auto v = viseme_from_name(l.fields[0])) {
        if (!allow_parts) fail(origin, l.number, "viseme parts rows do not belong in this table");
        if (l.fields.size() != 4)
          fail(origin, l.number, "expected: viseme jaw lip tongue (3 numbers in 0..1)");
        const auto vi = static_cast<std::size_t>(*v);
        if (parted[vi]) fail(origin, l.number, "viseme '" + first + "' has parts twice");
        parted[vi] = true;
        table.parts_[vi] = {number(origin, l.number, l.fields[1], "jaw"),
                            number(origin, l.number, l.fields[2], "lip"),
                            number(origin, l.number, l.fields[3], "tongue")};
        continue;
      }
      auto p = from_apple(l.fields[0]);
      if (!p)
        fail(origin, l.number,
             "'" + first + "' is neither a phoneme (Apple notation, Table 4) nor a viseme name");
      if (l.fields.size() != 2)
        fail(origin, l.number, "expected: phoneme viseme (a viseme name, 'neighbours' or 'none')");
      const auto pi = static_cast<std::size_t>(*p);
      if (mapped[pi]) fail(origin, l.number, "phoneme '" + first + "' is mapped twice");
      mapped[pi] = true;
      const std::string_view target = l.fields[1];
      if (target == "neighbours") {
        table.shape_[pi] = PhonemeShape::Neighbours;
      } else if (target == "none") {
        table.shape_[pi] = PhonemeShape::None;
      } else if (auto v = viseme_from_name(target)) {
        table.shape_[pi] = PhonemeShape::Own;
        table.viseme_[pi] = *v;
      } else {
        fail(origin, l.number, "unknown viseme '" + std::string(target) + "'");
      }
    }
  }

  void require_complete(std::string_view origin, bool parts_too) const {
    for (int i = 0; i < kPhonemeCount; ++i)
      if (!mapped[static_cast<std::size_t>(i)])
        throw std::invalid_argument(std::string(origin) + ": phoneme '" +
                                    std::string(apple_symbol(static_cast<Phoneme>(i))) +
                                    "' has no row");
    if (parts_too)
      for (int i = 0; i < kVisemeCount; ++i)
        if (!parted[static_cast<std::size_t>(i)])
          throw std::invalid_argument(std::string(origin) + ": viseme '" +
                                      std::string(kVisemeNames[static_cast<std::size_t>(i)]) +
                                      "' has no parts row");
  }
};

void VisemeTable::derive() {
  lip_heavy_.fill(false);
  for (int i = 0; i < kPhonemeCount; ++i) {
    const auto p = static_cast<Phoneme>(i);
    if (shape(p) == PhonemeShape::Own && is(p, kLipHeavy))
      lip_heavy_[static_cast<std::size_t>(viseme(p))] = true;
  }
}

const VisemeTable& VisemeTable::defaults() {
  static const VisemeTable t = [] {
    VisemeTableReader r;
    r.read(embedded::visemes_tsv, "coarticulation/data/visemes.tsv", false);
    r.require_complete("coarticulation/data/visemes.tsv", false);
    r.read(embedded::viseme_parts_tsv, "coarticulation/data/viseme_parts.tsv", true);
    r.require_complete("coarticulation/data/viseme_parts.tsv", true);
    r.table.derive();
    return r.table;
  }();
  return t;
}

VisemeTable VisemeTable::parse(std::string_view text, std::string_view origin) {
  VisemeTableReader r;
  r.table.parts_ = defaults().parts_;
  r.read(text, origin, true);
  r.require_complete(origin, false);
  r.table.derive();
  return r.table;
}

}  // namespace jali
