#include "coarticulation/motion_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coarticulation/smoothstep.h"

namespace jali {

double Pulse::strength(double t) const noexcept {
  if (t <= t0 || t >= t3) return 0.0;
  if (t < t1) return smoothstep((t - t0) / (t1 - t0));
  if (t <= t2) return 1.0;
  return 1.0 - smoothstep((t - t2) / (t3 - t2));
}

double Pulse::strength_slope(double t, bool right) const noexcept {
  // Pieces: (t0, t1) rise, [t1, t2] hold, (t2, t3) fall; outside 0.
  if (right ? (t >= t0 && t < t1) : (t > t0 && t <= t1))
    return smoothstep_slope((t - t0) / (t1 - t0)) / (t1 - t0);
  if (right ? (t >= t2 && t < t3) : (t > t2 && t <= t3))
    return -smoothstep_slope((t - t2) / (t3 - t2)) / (t3 - t2);
  return 0.0;
}

Pulse arc_pulse(const Articulation& a, double sustain_fraction) noexcept {
  Pulse p;
  p.t1 = a.start.seconds;
  p.t0 = p.t1 - a.onset;
  p.t2 = p.t1 + sustain_fraction * (a.end.seconds - a.start.seconds);
  p.t3 = p.t2 + a.offset;
  p.level = a.power;
  return p;
}

Pulse window_pulse(const Constraint& c, float level, bool cap) noexcept {
  Pulse p;
  p.t1 = c.start.seconds;
  p.t0 = p.t1 - c.ramp_in;
  p.t2 = c.end.seconds;
  p.t3 = p.t2 + c.ramp_out;
  p.level = level;
  p.cap = cap;
  return p;
}

namespace {

// The channel value and which pulse decides it (-1: no lift active, the value is 0).
struct Decided {
  double value;
  int who;
};

Decided decide(std::span<const Pulse> pulses, double t) noexcept {
  double lift = -1.0, capv = 2.0;  // any pulse inside its support counts, even at value 0
  int lift_who = -1, cap_who = -1;
  for (std::size_t i = 0; i < pulses.size(); ++i) {
    const Pulse& p = pulses[i];
    if (t <= p.t0 || t >= p.t3) continue;
    const double v = p.value(t);
    if (p.cap) {
      if (v < capv) capv = v, cap_who = static_cast<int>(i);
    } else if (v > lift) {
      lift = v, lift_who = static_cast<int>(i);
    }
  }
  if (lift_who < 0) return {0.0, -1};
  if (cap_who >= 0 && capv < lift) return {capv, cap_who};
  return {lift, lift_who};
}

}  // namespace

double channel_value(std::span<const Pulse> pulses, double t) noexcept {
  return std::clamp(decide(pulses, t).value, 0.0, 1.0);
}

namespace {

// The root of `d` in [lo, hi] when d changes sign there (bisection); false when it does not.
template <class F>
bool bisect_root(F&& d, double lo, double hi, double& root) {
  double dlo = d(lo);
  const double dhi = d(hi);
  if (dlo == 0.0 || dhi == 0.0 || (dlo < 0) == (dhi < 0)) return false;
  for (int it = 0; it < 80 && hi - lo > 1e-13; ++it) {
    const double m = 0.5 * (lo + hi);
    const double dm = d(m);
    if ((dm < 0) == (dlo < 0)) lo = m, dlo = dm;
    else hi = m;
  }
  root = 0.5 * (lo + hi);
  return true;
}

// Times in (a, b) where pulses p and q are equal. Inside (a, b) both are single cubics, so
// their difference's derivative is a quadratic: fitted through three points, its roots split
// (a, b) into monotone pieces, each holding at most one root.
void crossings(const Pulse& p, const Pulse& q, double a, double b, std::vector<double>& out) {
  auto d = [&](double u) { return p.value(u) - q.value(u); };
  auto dd = [&](double u) { return p.slope(u, true) - q.slope(u, true); };
  const double h = b - a;
  const double u1 = a + 0.5 * h;
  const double f0 = dd(a + 0.25 * h), f1 = dd(u1), f2 = dd(a + 0.75 * h);
  // d'(u1 + z h/4) = c2 z^2 + c1 z + c0
  const double c0 = f1, c1 = 0.5 * (f2 - f0), c2 = 0.5 * (f2 + f0) - f1;
  std::array<double, 4> splits{a, b, b, b};
  std::size_t n = 1;
  auto split_at = [&](double z) {
    const double u = u1 + z * 0.25 * h;
    if (u > a && u < b) splits[n++] = u;
  };
  if (std::fabs(c2) > 1e-12 * (std::fabs(c1) + std::fabs(c0) + 1e-300)) {
    const double disc = c1 * c1 - 4 * c2 * c0;
    if (disc >= 0) {
      const double r = std::sqrt(disc);
      split_at((-c1 - r) / (2 * c2));
      split_at((-c1 + r) / (2 * c2));
    }
  } else if (c1 != 0.0) {
    split_at(-c0 / c1);
  }
  splits[n++] = b;
  for (std::size_t x = 1; x < n; ++x)  // at most 4: insertion sort
    for (std::size_t y = x; y > 0 && splits[y] < splits[y - 1]; --y) std::swap(splits[y], splits[y - 1]);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    double r;
    if (bisect_root(d, splits[k], splits[k + 1], r)) out.push_back(r);
  }
}

}  // namespace

std::vector<Key> envelope_keys(std::span<const Pulse> pulses) {
  // Breakpoints: every corner of every pulse (caps only matter where some lift is).
  std::vector<double> times;
  times.reserve(pulses.size() * 4);
  bool any_lift = false;
  for (const Pulse& p : pulses) {
    any_lift = any_lift || !p.cap;
    times.insert(times.end(), {p.t0, p.t1, p.t2, p.t3});
  }
  if (!any_lift) return {};
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());

  // Sweep the intervals between breakpoints with the pulses active in each: a pulse is active
  // in (times[k], times[k+1]) when t0 <= times[k] and t3 >= times[k+1].
  std::vector<std::size_t> order(pulses.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return pulses[x].t0 < pulses[y].t0; });
  std::vector<Pulse> act, prev_act;       // active pulses (copies, for decide())
  std::vector<std::size_t> ids, prev_ids; // their indices in `pulses`: the identity of "who"
  std::size_t next = 0;
  auto who_in = [](const std::vector<Pulse>& set, const std::vector<std::size_t>& id, double t) {
    const int w = decide(set, t).who;
    return w < 0 ? -1 : static_cast<int>(id[static_cast<std::size_t>(w)]);
  };

  struct Candidate {
    double t;
    int left, right;  // deciding pulse just before / after t (index in `pulses`, -1 none)
    double value;
  };
  std::vector<Candidate> cands;
  std::vector<double> roots;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    prev_act.swap(act);
    prev_ids.swap(ids);
    act.clear();
    ids.clear();
    for (std::size_t j = 0; j < prev_act.size(); ++j)
      if (prev_act[j].t3 > t) act.push_back(prev_act[j]), ids.push_back(prev_ids[j]);
    while (next < order.size() && pulses[order[next]].t0 <= t) {
      const Pulse& p = pulses[order[next]];
      if (p.t3 > t) act.push_back(p), ids.push_back(order[next]);
      ++next;
    }
    const double before = k > 0 ? t - 1e-7 * (t - times[k - 1]) : t;
    const double after = k + 1 < times.size() ? t + 1e-7 * (times[k + 1] - t) : t;
    const int left = k > 0 ? who_in(prev_act, prev_ids, before) : -1;
    const int right = k + 1 < times.size() ? who_in(act, ids, after) : -1;
    cands.push_back({t, left, right, decide(act, t).value});
    if (k + 1 == times.size()) break;

    // Switches of the deciding pulse inside (t, times[k+1]) happen where two pulses are equal.
    const double a = t, b = times[k + 1];
    roots.clear();
    for (std::size_t x = 0; x < act.size(); ++x)
      for (std::size_t y = x + 1; y < act.size(); ++y) crossings(act[x], act[y], a, b, roots);
    std::sort(roots.begin(), roots.end());
    for (double r : roots) {
      const double eps = 1e-8 * (b - a);
      const int l = who_in(act, ids, std::max(a, r - eps));
      const int rr = who_in(act, ids, std::min(b, r + eps));
      if (l != rr) cands.push_back({r, l, rr, decide(act, r).value});
    }
  }

  std::vector<Key> keys;
  keys.reserve(cands.size());
  auto is_corner = [&](int who, double t) {
    const Pulse& p = pulses[static_cast<std::size_t>(who)];
    return t == p.t0 || t == p.t1 || t == p.t2 || t == p.t3;
  };
  for (const Candidate& c : cands) {
    // A point where the same pulse decides on both sides and has no corner is not a key.
    if (c.left == c.right && (c.left < 0 || !is_corner(c.left, c.t))) continue;
    Key key;
    key.t = MediaTime{c.t};
    key.value = static_cast<float>(std::clamp(c.value, 0.0, 1.0));
    if (c.left >= 0) key.slope_in = static_cast<float>(pulses[static_cast<std::size_t>(c.left)].slope(c.t, false));
    if (c.right >= 0) key.slope_out = static_cast<float>(pulses[static_cast<std::size_t>(c.right)].slope(c.t, true));
    keys.push_back(key);
  }
  return keys;
}

KeyedCurve::KeyedCurve(std::vector<Key> keys, float fallback)
    : keys_(std::move(keys)), fallback_(fallback) {
  std::sort(keys_.begin(), keys_.end(), [](const Key& a, const Key& b) { return a.t < b.t; });
}

float KeyedCurve::value(MediaTime t) const noexcept {
  if (keys_.empty()) return fallback_;
  if (t <= keys_.front().t) return keys_.front().value;
  if (t >= keys_.back().t) return keys_.back().value;
  auto it = std::upper_bound(keys_.begin(), keys_.end(), t,
                             [](MediaTime x, const Key& k) { return x < k.t; });
  const Key& b = *it;
  const Key& a = *(it - 1);
  const double h = b.t - a.t;
  if (h <= 0.0) return b.value;
  const double s = (t - a.t) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double v = (2 * s3 - 3 * s2 + 1) * a.value + (s3 - 2 * s2 + s) * h * a.slope_out +
                   (-2 * s3 + 3 * s2) * b.value + (s3 - s2) * h * b.slope_in;
  return static_cast<float>(std::clamp(v, 0.0, 1.0));
}

CurveSet CurveSet::build(std::span<const Articulation> articulations,
                         std::span<const Constraint> constraints, const VisemeTable& table,
                         const ModelParams& params) {
  std::array<std::vector<Pulse>, kChannelCount> pulses;
  auto sink = [&pulses](int ch, const Pulse& p) { pulses[static_cast<std::size_t>(ch)].push_back(p); };
  for (const Articulation& a : articulations) for_each_pulse(a, table, params, sink);
  for (const Constraint& c : constraints) for_each_pulse(c, table, sink);
  CurveSet s;
  for (int v = 0; v < kVisemeCount; ++v)
    s.visemes[static_cast<std::size_t>(v)] = KeyedCurve(envelope_keys(pulses[static_cast<std::size_t>(v)]));
  s.jaw = KeyedCurve(envelope_keys(pulses[kJawChannel]));
  return s;
}

void CurveSet::sample(MediaTime t, float ja, float li, Frame& out) const noexcept {
  out.t = t;
  out.ja = ja;
  out.li = li;
  for (int v = 0; v < kVisemeCount; ++v)
    out.visemes[static_cast<std::size_t>(v)] = visemes[static_cast<std::size_t>(v)].value(t);
  out.jaw = ja * jaw.value(t);
}

std::size_t CurveSet::viseme_key_count() const noexcept {
  std::size_t n = 0;
  for (const auto& c : visemes) n += c.keys().size();
  return n;
}

}  // namespace jali
