// Model tables as data: the default viseme map (docs/model.md) and parts, user tables' errors,
// model parameter validation.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include "coarticulation/model_params.h"
#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/viseme_table.h"

using namespace jali;

namespace {
std::string error_of(const std::string& text) {
  try {
    VisemeTable::parse(text, "rig.tsv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The default map, as text: a user table must restate every phoneme.
std::string full_map(const std::string& replace_line = "", const std::string& with = "") {
  std::string out;
  const auto& d = VisemeTable::defaults();
  for (int i = 0; i < kPhonemeCount; ++i) {
    const auto p = static_cast<Phoneme>(i);
    std::string line = std::string(apple_symbol(p)) + "\t";
    switch (d.shape(p)) {
      case PhonemeShape::Own: line += std::string(viseme_name(d.viseme(p))); break;
      case PhonemeShape::Neighbours: line += "neighbours"; break;
      case PhonemeShape::None: line += "none"; break;
    }
    out += (line == replace_line ? with : line) + "\n";
  }
  return out;
}
}  // namespace

TEST_CASE("viseme table: the defaults follow docs/model.md") {
  const auto& t = VisemeTable::defaults();
  for (Phoneme p : {Phoneme::AA, Phoneme::AO, Phoneme::AX, Phoneme::AY, Phoneme::AW}) CHECK(t.viseme(p) == Viseme::Ah);
  CHECK(t.viseme(Phoneme::UX) == Viseme::Uh);
  CHECK(t.viseme(Phoneme::ER) == Viseme::Eu);
  CHECK(t.viseme(Phoneme::IX) == Viseme::Schwa);
  for (Phoneme p : {Phoneme::m, Phoneme::b, Phoneme::p}) CHECK(t.viseme(p) == Viseme::MBP);
  for (Phoneme p : {Phoneme::S, Phoneme::C, Phoneme::Z, Phoneme::J}) CHECK(t.viseme(p) == Viseme::ShChZh);
  CHECK(t.viseme(Phoneme::N) == Viseme::GK);
  CHECK(t.shape(Phoneme::h) == PhonemeShape::Neighbours);
  CHECK(t.shape(Phoneme::Silence) == PhonemeShape::None);
  CHECK(t.shape(Phoneme::Breath) == PhonemeShape::None);
  for (Viseme v : {Viseme::U, Viseme::Oh, Viseme::W, Viseme::ShChZh}) CHECK(t.is_lip_heavy_viseme(v));
  CHECK_FALSE(t.is_lip_heavy_viseme(Viseme::Ah));
  CHECK_FALSE(t.is_lip_viseme(Viseme::LNTD));
  CHECK(t.is_lip_viseme(Viseme::MBP));
  for (int v = 0; v < kVisemeCount; ++v) {
    const auto& parts = t.parts(static_cast<Viseme>(v));
    CHECK(parts.jaw >= 0.0f);
    CHECK(parts.jaw <= 1.0f);
  }
  // Constraint 3: sibilant visemes bring the teeth together.
  CHECK(t.parts(Viseme::SZ).jaw == 0.0f);
  CHECK(t.parts(Viseme::ShChZh).jaw == 0.0f);
  // Every phoneme with an own shape maps to a viseme; the parse of its own text round-trips.
  const auto again = VisemeTable::parse(full_map(), "again");
  for (int i = 0; i < kPhonemeCount; ++i) {
    const auto p = static_cast<Phoneme>(i);
    CHECK(again.shape(p) == t.shape(p));
    if (t.shape(p) == PhonemeShape::Own) CHECK(again.viseme(p) == t.viseme(p));
  }
}

TEST_CASE("viseme table: a user's table can remap phonemes and replace parts") {
  const auto t = VisemeTable::parse(full_map("h\tneighbours", "h\tAh") + "Ah 0.5 0.5 0.5 # softer\n", "rig.tsv");
  CHECK(t.shape(Phoneme::h) == PhonemeShape::Own);
  CHECK(t.viseme(Phoneme::h) == Viseme::Ah);
  CHECK(t.parts(Viseme::Ah).jaw == 0.5f);
  CHECK(t.parts(Viseme::Aa).jaw == VisemeTable::defaults().parts(Viseme::Aa).jaw);
}

TEST_CASE("viseme table: errors name origin:line and what was expected") {
  CHECK(error_of(full_map("m\tMBP", "m\tMMM")) == "rig.tsv:" + std::to_string(28) + ": unknown viseme 'MMM'");
  CHECK(error_of(full_map() + "m MBP\n").find("rig.tsv:44: phoneme 'm' is mapped twice") == 0);
  CHECK(error_of(full_map("m\tMBP", "")).find("rig.tsv: phoneme 'm' has no row") == 0);
  CHECK(error_of(full_map() + "Ah 1.5 0 0\n").find("rig.tsv:44: jaw must be in 0..1") == 0);
  CHECK(error_of(full_map() + "Ah x 0 0\n").find("rig.tsv:44: expected a number for jaw") == 0);
  CHECK(error_of(full_map() + "Ah 1 0\n").find("rig.tsv:44: expected: viseme jaw lip tongue") == 0);
  CHECK(error_of("QQ Ah\n").find("rig.tsv:1: 'QQ' is neither a phoneme") == 0);
  CHECK(error_of("m MBP extra\n").find("rig.tsv:1: expected: phoneme viseme") == 0);
  CHECK(error_of("# only a comment\n\nm MBP\n").find("rig.tsv: phoneme 'AE' has no row") == 0);
}

TEST_CASE("model params: defaults are valid, out-of-range values are refused by name") {
  ModelParams p;
  CHECK_NOTHROW(p.validate());
  CHECK(p.power_stressed == 1.0f);
  CHECK(p.power_normal == 0.7f);
  CHECK(p.onset == 0.120);
  CHECK(p.lip_heavy_onset == 0.150);
  CHECK(p.frame == Catch::Detail::Approx(1.0 / 30));
  CHECK(p.max_onset() == 0.240);
  auto refused = [](ModelParams q, const char* field) {
    try {
      q.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  ModelParams q = p;
  q.onset = 0;
  CHECK(refused(q, "onset"));
  q = p;
  q.power_normal = 1.5f;
  CHECK(refused(q, "power_normal"));
  q = p;
  q.power_destressed = 0.9f;
  CHECK(refused(q, "power_normal"));
  q = p;
  q.lip_closure_others_max = 0.8f;
  CHECK(refused(q, "lip_closure_others_max"));
  q = p;
  q.sustain_fraction = std::nan("");
  CHECK(refused(q, "sustain_fraction"));
  q = p;
  q.frame = -1;
  CHECK(refused(q, "frame"));
}

TEST_CASE("onset table: parse and its errors") {
  const auto t = OnsetTable::parse("m 0.2 -\n", "onsets.tsv");
  CHECK(t.after_pause[static_cast<std::size_t>(Phoneme::m)] == 0.2);
  CHECK(std::isnan(t.after_vowel[static_cast<std::size_t>(Phoneme::m)]));
  CHECK(std::isnan(t.after_pause[static_cast<std::size_t>(Phoneme::p)]));
  auto err = [](const char* text) {
    try {
      OnsetTable::parse(text, "onsets.tsv");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(err("m 2 0.1\n").find("onsets.tsv:1: onset must be in") == 0);
  CHECK(err("q 0.1 0.1\n").find("onsets.tsv:1: unknown phoneme 'q'") == 0);
  CHECK(err("m 0.1\n").find("onsets.tsv:1: expected") == 0);
  CHECK(err("m 0.1 0.1\nm 0.1 0.1\n").find("onsets.tsv:2: phoneme 'm' listed twice") == 0);
}
