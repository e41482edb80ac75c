#include "runtime/formats/textgrid.h"

#include <cmath>
#include <initializer_list>
#include <utility>

#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/textgrid_lexer.h"

namespace jali {

namespace {

using Kind = TextGridTokenKind;

// Where in the grid a value belongs; formatted only when an error is reported.
struct Where {
  const char* item = nullptr;        // "interval", "point", "tier" or nullptr (the grid itself)
  long index = 0;                    // 1-based index of the item
  const std::string* tier = nullptr; // name of the tier being read, if known
  long declared = -1;                // the tier's declared item count, if known

  std::string describe() const {
    std::string s;
    if (item) s += std::string(" of ") + item + " " + std::to_string(index);
    if (tier) s += std::string(item ? " in" : " of") + " tier \"" + *tier + "\"";
    if (declared >= 0) s += ", declared size = " + std::to_string(declared);
    if (s.empty()) s = " of the TextGrid";
    return s;
  }
};

// The long format's label of a value: its words, e.g. {"intervals:", "size", "="}.
using Key = std::initializer_list<std::string_view>;

class StructureReader {
 public:
  StructureReader(std::vector<TextGridToken> tokens, const std::string& origin)
      : tokens_(std::move(tokens)), origin_(origin) {}

  TextGrid::Format format() const { return format_; }
  // Line where the last value read (or its label) starts.
  long last_line() const { return last_line_; }
  void set_format(TextGrid::Format f) { format_ = f; }

  // True if the next value carries a label (words before it): tells long from short format.
  bool next_value_has_label() const {
    return pos_ < tokens_.size() && tokens_[pos_].kind == Kind::Word;
  }

  std::string string(Key key, const char* what, const Where& where) {
    const Found f = next(key, what, where, "<string>");
    if (f.value->kind != Kind::String) fail(f, key, what, where, "<string>");
    return f.value->value;
  }

  double number(Key key, const char* what, const Where& where) {
    const Found f = next(key, what, where, "<number>");
    if (f.value->kind != Kind::Number) fail(f, key, what, where, "<number>");
    if (!std::isfinite(f.value->number))
      throw InputError::at(origin_, f.value->line,
                           std::string("expected a finite time in seconds for ") + what +
                               where.describe() + ", found '" + std::string(f.value->raw) + "'");
    return f.value->number;
  }

  long count(Key key, const char* what, const Where& where) {
    const Found f = next(key, what, where, "<count>");
    const double v = f.value->number;
    // 1e7 intervals is far beyond any alignment (about 28 hours of 10 ms phones) and keeps
    // a garbled size from asking for gigabytes.
    if (f.value->kind != Kind::Number || !(v >= 0.0) || v > 1e7 || v != std::floor(v))
      fail(f, key, what, where, "<count: a whole number 0..10000000>");
    return static_cast<long>(v);
  }

  bool flag(Key key, std::string_view if_true, std::string_view if_false, const char* what,
            const Where& where) {
    const std::string expected = "<" + std::string(if_true) + "> or <" + std::string(if_false) + ">";
    const Found f = next(key, what, where, expected.c_str());
    if (f.value->kind == Kind::Flag && f.value->value == if_true) return true;
    if (f.value->kind == Kind::Flag && f.value->value == if_false) return false;
    fail(f, key, what, where, expected.c_str());
  }

  // After the last tier only commentary may follow.
  void expect_end(std::size_t tiers) {
    std::size_t p = pos_;
    while (tokens_[p].kind == Kind::Word) ++p;
    if (tokens_[p].kind != Kind::End) {
      Found f{&tokens_[p], pos_, p - pos_, pos_ < p ? tokens_[pos_].line : tokens_[p].line};
      throw InputError::at(origin_, f.line,
                           "expected end of file after the " + std::to_string(tiers) +
                               " tier(s) the header declares (size = " + std::to_string(tiers) +
                               "), found " + found_text(f));
    }
  }

 private:
  struct Found {
    const TextGridToken* value;
    std::size_t first_word;
    std::size_t words;
    long line;  // where the value's label (or the value) starts
  };

  Found next(Key key, const char* what, const Where& where, const char* type) {
    const std::size_t first = pos_;
    while (tokens_[pos_].kind == Kind::Word) ++pos_;
    // The value's line is where its key starts (`xmax` of `intervals [3]: xmax =`), so that
    // the structural words of the line above ("intervals [3]:") do not count.
    const std::size_t words = pos_ - first;
    std::size_t key_at = words >= key.size() ? first + words - key.size() : first;
    // If the label has an '=', the key is the words before the first one (a garbled label
    // like "xmin = later xmax =" is reported where its first key is).
    std::size_t key_words_before_equals = 0;
    for (std::string_view w : key) {
      if (w == "=") break;
      ++key_words_before_equals;
    }
    for (std::size_t i = first; i < pos_; ++i) {
      if (tokens_[i].raw == "=") {
        key_at = i >= first + key_words_before_equals ? i - key_words_before_equals : first;
        break;
      }
    }
    Found f{&tokens_[pos_], first, words, words > 0 ? tokens_[key_at].line : tokens_[pos_].line};
    if (tokens_[pos_].kind != Kind::End) ++pos_;
    last_line_ = f.line;
    if (!label_matches(f, key)) fail(f, key, what, where, type);
    return f;
  }

  // Long format: the words before a value must end with its key, and hold no other '='
  // (a second '=' means a value is missing). Words without '=' before the key ("item [1]:",
  // "intervals [3]:") are structure for the reader and not checked. Short format: no words.
  bool label_matches(const Found& f, Key key) const {
    if (f.value->kind == Kind::End) return true;  // reported by the type check
    if (format_ == TextGrid::Format::Short) return f.words == 0;
    if (f.words < key.size()) return false;
    std::size_t k = f.first_word + f.words - key.size();
    for (std::string_view w : key)
      if (tokens_[k++].raw != w) return false;
    std::size_t equals = 0;
    for (std::size_t i = f.first_word; i < f.first_word + f.words; ++i)
      if (tokens_[i].raw == "=") ++equals;
    std::size_t key_equals = 0;
    for (std::string_view w : key)
      if (w == "=") ++key_equals;
    return equals == key_equals;
  }

  std::string found_text(const Found& f) const {
    if (f.value->kind == Kind::End && f.words == 0) return "end of file";
    std::string s;
    for (std::size_t i = f.first_word; i < f.first_word + f.words; ++i) {
      if (!s.empty()) s += ' ';
      s += tokens_[i].raw;
    }
    if (f.value->kind == Kind::End) return "'" + s + "' and then end of file";
    if (!s.empty()) s += ' ';
    std::string_view raw = f.value->raw;
    if (raw.size() > 60) {
      s += raw.substr(0, 60);
      s += "...";
    } else {
      s += raw;
    }
    return "'" + s + "'";
  }

  [[noreturn]] void fail(const Found& f, Key key, const char* what, const Where& where,
                         const char* type) const {
    std::string expected;
    if (format_ == TextGrid::Format::Long) {
      expected = "'";
      for (std::string_view w : key) {
        expected += w;
        expected += ' ';
      }
      expected += type;
      expected += "'";
    } else {
      expected = type;
    }
    throw InputError::at(origin_, f.line,
                         "expected " + expected + " (" + what + where.describe() + "), found " +
                             found_text(f));
  }

  std::vector<TextGridToken> tokens_;
  const std::string& origin_;
  std::size_t pos_ = 0;
  TextGrid::Format format_ = TextGrid::Format::Long;
  long last_line_ = 0;
};

void read_interval_tier(StructureReader& r, TextGridTier& tier) {
  const Where in_tier{nullptr, 0, &tier.name};
  const long n = r.count({"intervals:", "size", "="}, "number of intervals", in_tier);
  for (long i = 1; i <= n; ++i) {
    const Where w{"interval", i, &tier.name, n};
    TextGridInterval iv;
    iv.xmin = r.number({"xmin", "="}, "start", w);
    iv.line = r.last_line();
    iv.xmax = r.number({"xmax", "="}, "end", w);
    iv.text = r.string({"text", "="}, "label", w);
    iv.text_line = r.last_line();
    tier.intervals.push_back(std::move(iv));
  }
}

void read_point_tier(StructureReader& r, TextGridTier& tier) {
  const Where in_tier{nullptr, 0, &tier.name};
  const long n = r.count({"points:", "size", "="}, "number of points", in_tier);
  for (long i = 1; i <= n; ++i) {
    const Where w{"point", i, &tier.name, n};
    TextGridPoint p;
    p.time = r.number({"number", "="}, "time", w);
    p.line = r.last_line();
    p.mark = r.string({"mark", "="}, "mark", w);
    tier.points.push_back(std::move(p));
  }
}

}  // namespace

TextGrid parse_textgrid_structure(std::string_view utf8_text, const std::string& origin) {
  std::vector<TextGridToken> tokens = lex_textgrid(utf8_text, origin);
  StructureReader r(std::move(tokens), origin);
  TextGrid grid;
  const Where header{};

  const std::string file_type = r.string({"File", "type", "="}, "file type", header);
  if (file_type != "ooTextFile" && file_type != "ooTextFile short")
    throw InputError::at(origin, r.last_line(),
                         "expected File type = \"ooTextFile\" (a Praat text file), found \"" +
                             file_type + "\"");
  const std::string object_class = r.string({"Object", "class", "="}, "object class", header);
  if (object_class != "TextGrid")
    throw InputError::at(origin, r.last_line(),
                         "expected Object class = \"TextGrid\", found \"" + object_class + "\"");

  grid.format = r.next_value_has_label() ? TextGrid::Format::Long : TextGrid::Format::Short;
  r.set_format(grid.format);
  grid.xmin = r.number({"xmin", "="}, "start", header);
  grid.xmax = r.number({"xmax", "="}, "end", header);
  const bool has_tiers = r.flag({"tiers?"}, "exists", "absent", "whether there are tiers", header);
  const long n_tiers = has_tiers ? r.count({"size", "="}, "number of tiers", header) : 0;
  for (long t = 1; t <= n_tiers; ++t) {
    TextGridTier tier;
    const Where w{"tier", t, nullptr, n_tiers};
    const std::string tier_class = r.string({"class", "="}, "tier class", w);
    tier.line = r.last_line();
    if (tier_class == "IntervalTier") {
      tier.kind = TextGridTier::Kind::Interval;
    } else if (tier_class == "TextTier") {
      tier.kind = TextGridTier::Kind::Point;
    } else {
      throw InputError::at(origin, tier.line,
                           "tier " + std::to_string(t) +
                               ": expected class = \"IntervalTier\" or \"TextTier\", found \"" +
                               tier_class + "\"");
    }
    tier.name = r.string({"name", "="}, "tier name", w);
    const Where named{nullptr, 0, &tier.name};
    tier.xmin = r.number({"xmin", "="}, "start", named);
    tier.xmax = r.number({"xmax", "="}, "end", named);
    if (tier.kind == TextGridTier::Kind::Interval)
      read_interval_tier(r, tier);
    else
      read_point_tier(r, tier);
    grid.tiers.push_back(std::move(tier));
  }
  r.expect_end(static_cast<std::size_t>(n_tiers));
  return grid;
}

}  // namespace jali
