#pragma once
// Speech motion curves (paper §4.2 "Speech Motion Curves"; docs/model.md).
//
// Every ARTICULATE becomes a Pulse on its viseme's channel: 0 at start - onset, apex `power` at
// start, held to start + sustain_fraction (end - start), back to 0 `offset` later (the decay
// starts at the sustain point, as the paper's text says: "the apex is sustained ... to the
// point where 75% of the phoneme is complete, then it takes another 120 ms to decay").
// Between its keys a pulse moves along a smoothstep (cubic, flat at every key: no overshoot).
//
// A channel (one viseme, or the jaw) combines its pulses:
//   value(t) = min( max over lifts L(t), min over caps C(t) ),  0 when no lift is active
// lifts: articulations (and the floor of a lip constraint); caps: constraint windows that hold
// a channel down (C(t) = 1 - g(t) (1 - limit), g the window's 0..1 strength). Each term depends
// only on pulses whose support contains t, so a curve is final as soon as no later pulse can
// start before t (CoarticulationSolver::settled_until()).
//
// Sparse keys: the exact envelope of a channel as keys with one-sided slopes (cubic Hermite
// between keys). Most keys are flat (slopes 0); where two pulses cross, the key has the slopes
// of the pulse on each side. Sampling the keys gives the channel value to rounding (1e-9).
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "coarticulation/articulation.h"
#include "coarticulation/vocabulary/frame.h"
#include "coarticulation/vocabulary/media_time.h"
#include "coarticulation/model_params.h"
#include "coarticulation/viseme_table.h"

namespace jali {

struct Key {
  MediaTime t;
  float value = 0.0f;
  float slope_in = 0.0f;   // d value / d t (per second) arriving at the key; 0 = flat tangent
  float slope_out = 0.0f;  // ... leaving the key
  friend bool operator==(const Key&, const Key&) = default;
};

// A smooth pulse: 0 at t0, `level` over [t1, t2], 0 again at t3 (t0 <= t1 <= t2 <= t3).
// As a cap it holds its channel to at most 1 - g (1 - level), g = value / level in 0..1.
struct Pulse {
  double t0 = 0, t1 = 0, t2 = 0, t3 = 0;
  float level = 0.0f;
  bool cap = false;

  double strength(double t) const noexcept;  // g(t), 0..1
  // d g / d t, one-sided: from the left (right = false) or the right of t.
  double strength_slope(double t, bool right) const noexcept;
  double value(double t) const noexcept {  // the pulse's term in its channel
    const double g = strength(t);
    return cap ? 1.0 - g * (1.0 - level) : g * level;
  }
  double slope(double t, bool right) const noexcept {
    const double d = strength_slope(t, right);
    return cap ? -d * (1.0 - level) : d * level;
  }
};

Pulse arc_pulse(const Articulation& a, double sustain_fraction) noexcept;
Pulse window_pulse(const Constraint& c, float level, bool cap) noexcept;

// The channel value of a set of pulses at t (see the top comment).
double channel_value(std::span<const Pulse> pulses, double t) noexcept;

// The pulses that one articulation / constraint adds to each channel. Channel index:
// 0..kVisemeCount-1 = visemes (table order), kJawChannel = the jaw opening (before x JA).
inline constexpr int kJawChannel = kVisemeCount;
inline constexpr int kChannelCount = kVisemeCount + 1;
// Calls sink(channel, pulse) for every pulse `a` contributes.
template <class Sink>
void for_each_pulse(const Articulation& a, const VisemeTable& table, const ModelParams& params,
                    Sink&& sink) {
  Pulse p = arc_pulse(a, params.sustain_fraction);
  sink(static_cast<int>(a.viseme), p);
  if (a.jaw) {
    p.level = a.power * table.parts(a.viseme).jaw;
    if (p.level > 0.0f) sink(kJawChannel, p);
  }
}
template <class Sink>
void for_each_pulse(const Constraint& c, const VisemeTable& table, Sink&& sink) {
  if (c.kind == Constraint::Kind::JawClosure) {
    sink(kJawChannel, window_pulse(c, c.level, true));
    return;
  }
  sink(static_cast<int>(c.viseme), window_pulse(c, c.level, false));
  for (int v = 0; v < kVisemeCount; ++v) {
    const auto vis = static_cast<Viseme>(v);
    if (vis == c.viseme || !table.is_lip_viseme(vis) || table.is_lip_heavy_viseme(vis)) continue;
    sink(v, window_pulse(c, c.limit, true));
  }
}

// Sparse keys of the exact envelope of `pulses` (any order).
std::vector<Key> envelope_keys(std::span<const Pulse> pulses);

// A keyed curve: cubic Hermite between keys (flat keys give smoothstep: holding, smooth, no
// overshoot), the first / last value held outside the keys, `fallback` when there are none.
// Pure; also the representation of JA / LI (constant for now: one key, or none).
class KeyedCurve {
 public:
  KeyedCurve() = default;
  explicit KeyedCurve(std::vector<Key> keys, float fallback = 0.0f);
  static KeyedCurve constant(float v) { return KeyedCurve({}, v); }

  float value(MediaTime t) const noexcept;
  const std::vector<Key>& keys() const noexcept { return keys_; }

 private:
  std::vector<Key> keys_;
  float fallback_ = 0.0f;
};

// The offline curves of a whole render: one keyed curve per viseme plus the jaw opening
// (before x JA). Built from every drained articulation and constraint.
struct CurveSet {
  std::array<KeyedCurve, kVisemeCount> visemes;
  KeyedCurve jaw;

  static CurveSet build(std::span<const Articulation> articulations,
                        std::span<const Constraint> constraints, const VisemeTable& table,
                        const ModelParams& params);
  // Fills out.t, out.ja, out.li, out.jaw and out.visemes (index, stream, wall times untouched).
  void sample(MediaTime t, float ja, float li, Frame& out) const noexcept;
  std::size_t viseme_key_count() const noexcept;
};

}  // namespace jali
