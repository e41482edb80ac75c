#include "pitch_path.h"

#include <algorithm>
#include <cmath>

namespace jali::analysis {

PitchPath::PitchPath(const PitchPathConfig& config) : config_(config) {
  const double correction = 0.01 / config_.time_step;  // Pitch_pathFinder, "20011015"
  jump_cost_ = config_.octave_jump_cost * correction;
  vuv_cost_ = config_.voiced_unvoiced_cost * correction;
  std::size_t size = 1;
  while (size < static_cast<std::size_t>(std::max(0, config_.lookahead)) + 2) size *= 2;
  nodes_.resize(size);
  psi_.resize(size);
}

bool PitchPath::push(const PitchCandidates& c, double intensity, PitchDecision& decided) noexcept {
  Node& cur = nodes_[slot(pushed_)];
  BackPointers& psi = psi_[slot(pushed_)];
  cur.count = c.count;
  // Local strengths: the unvoiced candidate gets the voicing threshold plus a bonus that
  // grows as the frame gets quieter relative to the loudest sound (silence threshold).
  double unvoiced = config_.silence_threshold <= 0.0
                        ? 0.0
                        : 2.0 - intensity / (config_.silence_threshold / (1.0 + config_.voicing_threshold));
  unvoiced = config_.voicing_threshold + std::max(0.0, unvoiced);
  for (int i = 0; i < c.count; ++i) {
    const double f = c.frequency[static_cast<std::size_t>(i)];
    cur.frequency[i] = f;
    cur.delta[i] = voiced(f) ? c.strength[static_cast<std::size_t>(i)] -
                                   config_.octave_cost * std::log2(config_.ceiling_hz / f)
                             : unvoiced;
    psi[static_cast<std::size_t>(i)] = 0;
  }
  if (pushed_ > 0) {
    const Node& prev = nodes_[slot(pushed_ - 1)];
    double best_overall = -1e300;
    for (int i = 0; i < c.count; ++i) {
      const double f2 = cur.frequency[i];
      const bool v2 = voiced(f2);
      double maximum = -1e300;
      int place = 0;
      for (int j = 0; j < prev.count; ++j) {
        const double f1 = prev.frequency[j];
        const bool v1 = voiced(f1);
        const double cost = !v2 ? (!v1 ? 0.0 : vuv_cost_)
                                : (!v1 ? vuv_cost_ : jump_cost_ * std::fabs(std::log2(f1 / f2)));
        const double value = prev.delta[j] - cost + cur.delta[i];
        if (value > maximum) {
          maximum = value;
          place = j;
        }
      }
      cur.delta[i] = maximum;
      psi[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(place);
      best_overall = std::max(best_overall, maximum);
    }
    // Keep the scores bounded on endless streams (the arg-max is unchanged).
    for (int i = 0; i < c.count; ++i) cur.delta[i] -= best_overall;
  }
  ++pushed_;
  if (pushed_ - decided_ > config_.lookahead) {
    decided = decide(decided_);
    ++decided_;
    return true;
  }
  return false;
}

PitchDecision PitchPath::decide(std::int64_t k) noexcept {
  // Best end state of what is known, then back to frame k.
  const std::int64_t last = pushed_ - 1;
  const Node& end = nodes_[slot(last)];
  int place = 0;
  double maximum = end.delta[0];
  for (int i = 1; i < end.count; ++i)
    if (end.delta[i] > maximum) {
      maximum = end.delta[i];
      place = i;
    }
  for (std::int64_t f = last; f > k; --f) place = psi_[slot(f)][static_cast<std::size_t>(place)];
  const Node& n = nodes_[slot(k)];
  PitchDecision d;
  d.frame = k;
  d.candidate = place;
  d.f0_hz = n.frequency[place];
  d.voiced = voiced(d.f0_hz);
  if (!d.voiced) d.f0_hz = 0.0;
  return d;
}

bool PitchPath::flush(PitchDecision& decided) noexcept {
  if (decided_ >= pushed_) return false;
  decided = decide(decided_);
  ++decided_;
  return true;
}

}  // namespace jali::analysis
