#pragma once
// The phoneme -> viseme map and each viseme's jaw / lip / tongue parts (docs/model.md, paper §3.2),
// as data: the defaults are data/visemes.tsv and data/viseme_parts.tsv, embedded at build time;
// a user's rig may bring its own table (VisemeTable::parse). Built at configuration time; after
// that every query is a fixed-size array look-up (no allocation), safe on any thread.
#include <array>
#include <optional>
#include <string_view>

#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/vocabulary/viseme.h"

namespace jali {

// What a phoneme shows on the face.
enum class PhonemeShape : std::uint8_t {
  Own,         // its own viseme
  Neighbours,  // none of its own: takes its neighbours' lip shape (h)
  None,        // a pause (convention 3)
};

struct VisemeParts {
  float jaw = 0.0f;     // jd(p): jaw opening at full JA, 0..1
  float lip = 0.0f;     // au(p): lip action, 0..1; 0 = tongue-only viseme (habit 5)
  float tongue = 0.0f;  // td(p): tongue action, 0..1
};

class VisemeTable {
 public:
  // The embedded default table (parsed once, thread-safe).
  static const VisemeTable& defaults();

  // A user-supplied table: rows "phoneme viseme" (viseme name, "neighbours" or "none") and,
  // optionally, "viseme jaw lip tongue" rows replacing the default parts. Every phoneme must
  // have exactly one map row. Throws std::invalid_argument("origin:line: ...") on any error.
  static VisemeTable parse(std::string_view text, std::string_view origin);

  PhonemeShape shape(Phoneme p) const { return shape_[idx(p)]; }
  // The phoneme's own viseme; meaningful only when shape(p) == PhonemeShape::Own.
  Viseme viseme(Phoneme p) const { return viseme_[idx(p)]; }
  const VisemeParts& parts(Viseme v) const { return parts_[static_cast<std::size_t>(v)]; }

  // A lip viseme has lip action (lip part > 0); tongue-only visemes (LNTD, GK) do not.
  bool is_lip_viseme(Viseme v) const { return parts(v).lip > 0.0f; }
  // The phoneme has a lip shape of its own: Own shape with a lip viseme.
  bool has_lip_shape(Phoneme p) const {
    return shape(p) == PhonemeShape::Own && is_lip_viseme(viseme(p));
  }
  // A viseme that some lip-heavy phoneme (UW OW OY w S Z J C) maps to (habits 2-4).
  bool is_lip_heavy_viseme(Viseme v) const { return lip_heavy_[static_cast<std::size_t>(v)]; }

 private:
  static std::size_t idx(Phoneme p) { return static_cast<std::size_t>(p); }
  void derive();

  std::array<PhonemeShape, kPhonemeCount> shape_{};
  std::array<Viseme, kPhonemeCount> viseme_{};
  std::array<VisemeParts, kVisemeCount> parts_{};
  std::array<bool, kVisemeCount> lip_heavy_{};

  friend struct VisemeTableReader;
};

// The viseme named `name` ("Ah", "MBP", ...), if any.
std::optional<Viseme> viseme_from_name(std::string_view name);

}  // namespace jali
