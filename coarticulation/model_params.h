#pragma once
// Parameters of the co-articulation model (paper §4.2; docs/model.md), with units, ranges and
// defaults. Configuration-time only: validate() throws std::invalid_argument naming the field;
// the solver and sampler take a validated copy and never change it.
#include <array>
#include <limits>
#include <string_view>

#include "coarticulation/vocabulary/phoneme.h"

namespace jali {

// Context-specific onsets (seconds) for phonemes measured by Chandrasekaran et al. 2009 (paper
// §4.2): one value after a pause (or at the start of the stream), one after a vowel. NaN = not
// measured: the default onset applies. Defaults: data/onsets.tsv.
struct OnsetTable {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  std::array<double, kPhonemeCount> after_pause;
  std::array<double, kPhonemeCount> after_vowel;

  OnsetTable();  // empty: every entry kNone
  static const OnsetTable& defaults();
  // Rows "phoneme after_pause after_vowel" (Apple notation, seconds; "-" = not measured).
  // Throws std::invalid_argument("origin:line: ...").
  static OnsetTable parse(std::string_view text, std::string_view origin);
};

struct ModelParams {
  // Amplitude (§4.2 "Amplitude", convention 1/2; docs/model.md), viseme power 0..1.
  // Defaults: the Appendix A.1 walkthrough (stressed 10/10, normal 7/10) and the §4.2 text's
  // 3 (of 10) for the phonemes of a de-stressed word.
  float power_stressed = 1.0f;     // lexically stressed vowel of a normal word
  float power_normal = 0.7f;       // everything else, and a stressed vowel of a de-stressed word
  float power_destressed = 0.3f;   // the other phonemes of a de-stressed function word
  bool secondary_stress_is_high = false;  // whether stress 2 counts as "lexically stressed"

  // Speech motion curves (§4.2), seconds.
  double onset = 0.120;            // first motion -> apex (the apex is at the sound's start)
  double offset = 0.120;           // decay to zero after the sustain point
  double lip_heavy_onset = 0.150;  // habit 2: lip-heavy visemes start early ...
  double lip_heavy_offset = 0.150; // ... and end late
  double sustain_fraction = 0.75;  // apex held to start + 0.75 (end - start)
  OnsetTable context_onsets = OnsetTable::defaults();  // m p b f after a pause / a vowel

  // Habits 6/7: "one frame" as the paper's animation rate (30 fps), a model parameter: not the
  // output frame rate.
  double frame = 1.0 / 30.0;

  // Convention 3: a pause holds the open lip shapes showing at its start for up to this long
  // (seconds; 0 = never hold). Lip-closing shapes (MBP, FV) are never held.
  double pause_hold = 0.25;

  // Constraints 1/2 (bilabials close the lips, labiodentals touch lip to teeth): over the
  // phoneme, the constraint's viseme is raised to at least `lip_closure_min` and every other
  // non-lip-heavy lip viseme is held to at most `lip_closure_others_max` (whatever the word's
  // amplitude: a constraint outranks a convention).
  float lip_closure_min = 0.5f;
  float lip_closure_others_max = 0.3f;
  // Ramp (seconds) into and out of a constraint window (lip or jaw closure); never reaches past
  // the neighbouring phonemes' midpoints.
  double constraint_ramp = 0.060;

  // Default JA / LI until the audio estimator drives them (paper Fig. 4: JA=0.333, LI=0.5).
  float ja = 0.333f;
  float li = 0.5f;

  // Throws std::invalid_argument naming the first field out of range.
  void validate() const;
  // The longest lead any articulation can have before its sound (max of every onset): the
  // model part of the streaming horizon H (docs/engine.md).
  double max_onset() const;
  // The onset of phoneme p after a phoneme of class `prev_is_pause` / `prev_is_vowel`.
  double onset_for(Phoneme p, bool prev_is_pause, bool prev_is_vowel) const;
};

}  // namespace jali
