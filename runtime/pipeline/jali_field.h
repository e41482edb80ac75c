#pragma once
// The JA/LI field over time, from the keys the estimator produces (paper §4.3: one key per
// candidate phoneme, the value held between candidates). A key at t with value v starts a
// smoothstep ramp from whatever the curve shows at t to v, lasting `ramp` seconds; a key that
// comes before the ramp is over starts the next ramp from the value reached. The curve is causal
// (its value at t depends only on keys at or before t), so a stream can evaluate it as keys arrive.
#include <span>
#include <vector>

#include "coarticulation/smoothstep.h"
#include "runtime/pipeline/keyed_channel.h"

namespace jali {

class FieldRamp {
 public:
  FieldRamp(float initial, double ramp) : to_(initial), ramp_(ramp, initial) {}

  // Keys in nondecreasing time.
  void key(double t, float v) noexcept {
    ramp_.start(t, value(t));
    to_ = v;
  }
  float value(double t) const noexcept { return ramp_.value(t, to_); }
  // d value / d t just before t (the tangent a key placed at t arrives with).
  double slope(double t) const noexcept { return ramp_.slope(t, to_); }

 private:
  float to_;
  SmoothstepRamp ramp_;
};

struct FieldKey {
  double t;
  float v;
};

// The exact sparse keys of a FieldRamp fed `keys`: each key adds the point where its ramp starts
// (with the tangent it arrives with) and, unless the next key interrupts it, where it ends.
inline std::vector<ChannelKey> field_ramp_keys(std::span<const FieldKey> keys, float initial,
                                               double ramp) {
  std::vector<ChannelKey> out;
  FieldRamp curve(initial, ramp);
  out.push_back({0.0, initial, 0.0, 0.0});
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const double t = keys[i].t;
    const double arriving = curve.slope(t);
    const float at = curve.value(t);
    if (t > out.back().t) out.push_back({t, at, arriving, 0.0});
    else out.back() = {out.back().t, at, out.back().slope_in, 0.0};
    curve.key(t, keys[i].v);
    const bool interrupted = i + 1 < keys.size() && keys[i + 1].t < t + ramp;
    if (!interrupted && keys[i].v != at) out.push_back({t + ramp, keys[i].v, 0.0, 0.0});
  }
  return out;
}

}  // namespace jali
