#pragma once
// Constraint audit (pure): how many phonemes meet the constraints of articulation in rendered
// frames (paper §4.2 constraints 1-3). `jali render --audit` runs it over a corpus.
//   bilabial    at the phoneme's temporal midpoint, MBP >= 0.5 and no other lip viseme is larger
//               (lip-heavy visemes aside: habit 4 co-articulates them)
//   labiodental the same with FV
//   sibilant    at the midpoint, jaw <= half the largest jaw at the midpoints of its neighbouring
//               vowels (the nearest vowel before and after, at most 4 phonemes away, not across a
//               pause); a sibilant without neighbouring vowels is not counted
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "coarticulation/vocabulary/frame.h"
#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/viseme_table.h"

namespace jali {

struct ConstraintShare {
  std::size_t checked = 0;
  std::size_t satisfied = 0;
  double share() const { return checked == 0 ? 1.0 : static_cast<double>(satisfied) / checked; }
};

struct AuditFailure {
  enum class Which { Bilabial, Labiodental, Sibilant } which;
  std::size_t event;   // index into the events given
  MediaTime t;         // the midpoint sampled
  float value;         // MBP / FV (or the largest other lip viseme) / jaw
  float bound;         // what it had to reach (>=) or stay under (<=)
};

struct AuditReport {
  ConstraintShare bilabial, labiodental, sibilant;
  std::vector<AuditFailure> failures;  // the first max_failures
};

// `sample(t, frame)` renders the frame at t; it is called at nondecreasing t (so a streaming
// FrameSampler fed the whole render works, as does CurveSet::sample).
AuditReport audit_constraints(std::span<const PhonemeEvent> events, const VisemeTable& table,
                              const std::function<void(MediaTime, Frame&)>& sample,
                              std::size_t max_failures = 32);

}  // namespace jali
