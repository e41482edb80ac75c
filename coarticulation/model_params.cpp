#include "coarticulation/model_params.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/table_text.h"
#include "onsets_tsv.h"

namespace jali {

namespace {

[[noreturn]] void fail(std::string_view origin, std::size_t line, const std::string& what) {
  throw std::invalid_argument(std::string(origin) + ":" + std::to_string(line) + ": " + what);
}

double seconds(std::string_view origin, std::size_t line, std::string_view field) {
  if (field == "-") return OnsetTable::kNone;
  std::string s(field);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno != 0 || !std::isfinite(v))
    fail(origin, line, "expected seconds or '-', got '" + s + "'");
  if (v < 0.001 || v > 1.0) fail(origin, line, "onset must be in 0.001..1 s, got " + s);
  return v;
}

void check(bool ok, const char* field, const char* range, double value) {
  if (!ok)
    throw std::invalid_argument(std::string("model parameter ") + field + " must be " + range +
                                ", got " + std::to_string(value));
}

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

OnsetTable::OnsetTable() {
  after_pause.fill(kNone);
  after_vowel.fill(kNone);
}

const OnsetTable& OnsetTable::defaults() {
  static const OnsetTable t = parse(embedded::onsets_tsv, "coarticulation/data/onsets.tsv");
  return t;
}

OnsetTable OnsetTable::parse(std::string_view text, std::string_view origin) {
  OnsetTable t;
  std::array<bool, kPhonemeCount> seen{};
  for (const auto& l : detail::split_table(text)) {
    if (l.fields.size() != 3) fail(origin, l.number, "expected: phoneme after_pause after_vowel");
    auto p = from_apple(l.fields[0]);
    if (!p) fail(origin, l.number, "unknown phoneme '" + std::string(l.fields[0]) + "'");
    const auto i = static_cast<std::size_t>(*p);
    if (seen[i]) fail(origin, l.number, "phoneme '" + std::string(l.fields[0]) + "' listed twice");
    seen[i] = true;
    t.after_pause[i] = seconds(origin, l.number, l.fields[1]);
    t.after_vowel[i] = seconds(origin, l.number, l.fields[2]);
  }
  return t;
}

void ModelParams::validate() const {
  check(in(power_stressed, 0, 1), "power_stressed", "in 0..1", power_stressed);
  check(in(power_normal, 0, 1), "power_normal", "in 0..1", power_normal);
  check(in(power_destressed, 0, 1), "power_destressed", "in 0..1", power_destressed);
  check(power_destressed <= power_normal && power_normal <= power_stressed, "power_normal",
        "between power_destressed and power_stressed", power_normal);
  check(in(onset, 0.001, 1), "onset", "in 0.001..1 s", onset);
  check(in(offset, 0.001, 1), "offset", "in 0.001..1 s", offset);
  check(in(lip_heavy_onset, 0.001, 1), "lip_heavy_onset", "in 0.001..1 s", lip_heavy_onset);
  check(in(lip_heavy_offset, 0.001, 1), "lip_heavy_offset", "in 0.001..1 s", lip_heavy_offset);
  check(in(sustain_fraction, 0, 1), "sustain_fraction", "in 0..1", sustain_fraction);
  for (int i = 0; i < kPhonemeCount; ++i) {
    const double a = context_onsets.after_pause[static_cast<std::size_t>(i)];
    const double b = context_onsets.after_vowel[static_cast<std::size_t>(i)];
    check(std::isnan(a) || in(a, 0.001, 1), "context_onsets.after_pause", "in 0.001..1 s", a);
    check(std::isnan(b) || in(b, 0.001, 1), "context_onsets.after_vowel", "in 0.001..1 s", b);
  }
  check(in(frame, 1e-4, 0.5), "frame", "in 0.0001..0.5 s", frame);
  check(in(pause_hold, 0, 10), "pause_hold", "in 0..10 s", pause_hold);
  check(in(lip_closure_min, 0.01, 1), "lip_closure_min", "in 0.01..1", lip_closure_min);
  check(in(lip_closure_others_max, 0, 1) && lip_closure_others_max <= lip_closure_min,
        "lip_closure_others_max", "in 0..lip_closure_min", lip_closure_others_max);
  check(in(constraint_ramp, 0.001, 0.5), "constraint_ramp", "in 0.001..0.5 s", constraint_ramp);
  check(in(ja, 0, 1), "ja", "in 0..1", ja);
  check(in(li, 0, 1), "li", "in 0..1", li);
}

double ModelParams::max_onset() const {
  double m = std::max(onset, lip_heavy_onset);
  for (int i = 0; i < kPhonemeCount; ++i) {
    const double a = context_onsets.after_pause[static_cast<std::size_t>(i)];
    const double b = context_onsets.after_vowel[static_cast<std::size_t>(i)];
    if (!std::isnan(a)) m = std::max(m, a);
    if (!std::isnan(b)) m = std::max(m, b);
  }
  return m;
}

double ModelParams::onset_for(Phoneme p, bool prev_is_pause, bool prev_is_vowel) const {
  if (is(p, kLipHeavy)) return lip_heavy_onset;
  const auto i = static_cast<std::size_t>(p);
  if (prev_is_pause && !std::isnan(context_onsets.after_pause[i]))
    return context_onsets.after_pause[i];
  if (prev_is_vowel && !std::isnan(context_onsets.after_vowel[i]))
    return context_onsets.after_vowel[i];
  return onset;
}

}  // namespace jali
