#pragma once
// What the co-articulation solver produces (paper Fig. 10): one Articulation per ARTICULATE call
// that survives co-articulation (after merging duplicates, habit 1), and one Constraint per
// close_jaw / ensure_lips_close / ensure_lowerlip_close call. Both are plain values: the solver
// drains them into caller-provided spans; the frame sampler and the curve builder consume them.
#include <cstdint>

#include "coarticulation/vocabulary/media_time.h"
#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/vocabulary/viseme.h"

namespace jali {

// ARTICULATE(viseme, power, start, end, onset, offset): keys 0 at start - onset, `power` at
// start (the apex coincides with the sound), sustained to start + sustain_fraction (end - start),
// back to 0 `offset` seconds later (paper §4.2 "Speech Motion Curves"; docs/model.md).
struct Articulation {
  Viseme viseme = Viseme::Ah;
  Phoneme phoneme = Phoneme::Silence;  // the phoneme whose viseme this is (first of a merge)
  float power = 0.0f;                  // apex weight, 0..1
  MediaTime start;                     // apex
  MediaTime end;                       // end of the (possibly extended) span
  double onset = 0.0;                  // seconds before `start` the motion begins
  double offset = 0.0;                 // seconds the decay takes
  std::uint32_t first_event = 0;       // index (push order) of the first phoneme event covered
  std::uint32_t last_event = 0;        // ... and of the last
  bool jaw = true;  // whether the viseme's jaw part opens the jaw (false for obstruents, nasals
                    // and sibilants: habit 6 "no effect on jaw", or a closure caps it anyway)

  friend bool operator==(const Articulation&, const Articulation&) = default;
};

// A window over one phoneme in which a constraint of articulation holds (paper §4.2 constraints
// 1-3, habits 6/7; Fig. 10 close_jaw / ensure_lips_close / ensure_lowerlip_close). Its strength
// rises from 0 at start - ramp_in to 1 at start, stays 1 to end, falls to 0 at end + ramp_out;
// ramps never reach past the neighbouring phonemes' midpoints.
struct Constraint {
  enum class Kind : std::uint8_t {
    JawClosure,  // jaw opening capped at `level` (x JA): sibilants; long or clustered obstruents/nasals
    LipClosure,  // bilabial: `viseme` (MBP) >= `level`, other non-lip-heavy lip visemes <= `limit`
    LowerLip,    // labiodental: same with FV
  };
  Kind kind = Kind::JawClosure;
  Phoneme phoneme = Phoneme::Silence;
  Viseme viseme = Viseme::MBP;  // the constrained phoneme's viseme
  MediaTime start;
  MediaTime end;
  double ramp_in = 0.0;   // seconds
  double ramp_out = 0.0;  // seconds
  float level = 0.0f;     // JawClosure: jaw cap (the viseme's jaw part); Lip*: floor of `viseme`
  float limit = 1.0f;     // Lip*: cap of the other lip visemes; JawClosure: unused (1)
  std::uint32_t event = 0;  // index of the phoneme event

  friend bool operator==(const Constraint&, const Constraint&) = default;
};

}  // namespace jali
