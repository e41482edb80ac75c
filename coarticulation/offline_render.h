#pragma once
// The offline render: the same incremental solver fed a whole file, with
// everything it produced kept for writers (ARTICULATE lists, sparse keys, per-frame tables).
// Configuration-time code: allocates freely.
#include <span>
#include <vector>

#include "coarticulation/motion_curve.h"
#include "coarticulation/solver.h"

namespace jali {

struct OfflineRender {
  std::vector<Articulation> articulations;  // in the order the solver finalized them
  std::vector<Constraint> constraints;
  CurveSet curves;                          // sparse keys per viseme + jaw
  CoarticulationSolver::Counters counters;  // refused events by reason
};

// Runs the solver over `events` (time order; refused events are counted in `counters`).
OfflineRender render_offline(std::span<const PhonemeEvent> events, const ModelParams& params,
                             const VisemeTable& table);

}  // namespace jali
