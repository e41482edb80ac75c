#pragma once
// The smoothstep s(u) = 3u² − 2u³ on [0, 1]: flat at both ends, so a curve made of it neither
// jumps, overshoots nor kinks at a key. Every smoothstep curve is made of these: the pulses of
// the motion curves (motion_curve.h), the JA/LI field's ramps (runtime/pipeline/jali_field.h) and
// the crossfade of a JA/LI override (runtime/pipeline/voice_pipeline.cpp).
#include <limits>

namespace jali {

inline double smoothstep(double u) noexcept { return u * u * (3.0 - 2.0 * u); }
// d/du of scale · s(u). (One expression for every caller, evaluated left to right: the same
// bits for a pulse, scale 1, as for a ramp.)
inline double smoothstep_slope(double u, double scale = 1.0) noexcept { return scale * 6.0 * u * (1.0 - u); }

// A smoothstep ramp in time: from `from` at t0 to a goal `duration` seconds later. The goal is
// named at each evaluation, so it may be a fixed key value or a source that moves under the
// ramp (a crossfade). Before t0 it shows `from`; after the ramp, the goal. Pure arithmetic:
// no allocation, safe anywhere.
class SmoothstepRamp {
 public:
  // A ramp that has long ended (t0 = -inf): value() is the goal from the start.
  SmoothstepRamp(double duration, float from) : from_(from), duration_(duration) {}

  void start(double t0, float from) noexcept {
    t0_ = t0;
    from_ = from;
  }
  float value(double t, float goal) const noexcept {
    if (t >= t0_ + duration_) return goal;
    if (t <= t0_) return from_;
    return static_cast<float>(from_ + (goal - from_) * smoothstep((t - t0_) / duration_));
  }
  // d value / d t at t (0 outside the ramp).
  double slope(double t, float goal) const noexcept {
    if (t <= t0_ || t >= t0_ + duration_) return 0.0;
    return smoothstep_slope((t - t0_) / duration_, goal - from_) / duration_;
  }

 private:
  double t0_ = -std::numeric_limits<double>::infinity();
  float from_;
  double duration_;
};

}  // namespace jali
