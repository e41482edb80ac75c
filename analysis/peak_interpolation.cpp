#include "peak_interpolation.h"

#include "lanes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

namespace jali::analysis {

namespace {

// y at 1-based position i.
inline double at(std::span<const double> y, long i) { return y[static_cast<std::size_t>(i - 1)]; }

// State of one half of the windowed-sinc sum: samples i = first, first + dir, ... with
// phase = pi * |x - first| at the first sample and half_sin = sin(phase) / 2 (the same for
// both halves: sin(pi f) = sin(pi (1 - f))). The sinc's sine flips sign every sample; the
// window's cosine is advanced by rotation (sin/cos of the step given) instead of calling
// cos() per term.
struct HalfSum {
  long i;
  double phase, half_sin, sw, cw, sum = 0.0;
  HalfSum(long first, double phase0, double half_sin0, double depth)
      : i(first), phase(phase0), half_sin(half_sin0), sw(std::sin(phase0 / depth)), cw(std::cos(phase0 / depth)) {}
  void add(std::span<const double> y, int dir, double sin_step, double cos_step) {
    sum += at(y, i) * (half_sin / phase * (1.0 + cw));
    i += dir;
    phase += std::numbers::pi;
    half_sin = -half_sin;
    const double s = cw * sin_step + sw * cos_step;
    cw = cw * cos_step - sw * sin_step;
    sw = s;
  }
};

// sin and cos of pi / (depth + 0.5) for the depths used (0 .. 700): the same values as
// computing them per call, computed once.
struct StepTable {
  static constexpr int kMaxDepth = 700;
  double sin_step[kMaxDepth + 1], cos_step[kMaxDepth + 1];
  StepTable() {
    for (int d = 0; d <= kMaxDepth; ++d) {
      const double step = std::numbers::pi / (static_cast<double>(d) + 0.5);
      sin_step[d] = std::sin(step);
      cos_step[d] = std::cos(step);
    }
  }
};

const StepTable& step_table() {
  static const StepTable table;
  return table;
}
const StepTable& kWarmStepTable = step_table();  // built at load time, not in a real-time call

// For the common depths (<= 70: sinc-30 and sinc-70) the window's cosine at term n is
// cos(a + n step) = cos(a) cos(n step) - sin(a) sin(n step), with cos(n step), sin(n step)
// tabulated: the terms no longer depend on each other and go four at a time.
struct WindowTable {
  static constexpr int kMaxDepth = 70;
  double cos_n[kMaxDepth + 1][kMaxDepth], sin_n[kMaxDepth + 1][kMaxDepth];  // n < d used
  WindowTable() : cos_n{}, sin_n{} {
    for (int d = 1; d <= kMaxDepth; ++d) {
      const double step = std::numbers::pi / (static_cast<double>(d) + 0.5);
      for (int n = 0; n < d; ++n) {
        cos_n[d][n] = std::cos(n * step);
        sin_n[d][n] = std::sin(n * step);
      }
    }
  }
};

const WindowTable& window_table() {
  static const WindowTable table;
  return table;
}
const WindowTable& kWarmWindowTable = window_table();

using Doubles = double __attribute__((vector_size(32)));

// Both halves of the sum, each: sum over n < depth of y(first + dir n) * s_n (1 + cos(a + n step)) / (a + n pi),
// s_n = half_sin (-1)^n, a = phase of the first term (left: dir -1 from midleft, right: dir +1
// from midright). The halves run in one loop: two independent addition chains overlap, and
// each half adds its terms in the same order as alone, so the result is the same.
[[gnu::always_inline]] inline double table_sum(std::span<const double> y, long midleft, long midright, long depth,
                                               double a_left, double a_right, double half_sin,
                                               double window_depth) noexcept {
  const WindowTable& t = window_table();
  const double* cn = t.cos_n[depth];
  const double* sn = t.sin_n[depth];
  const double cl = std::cos(a_left / window_depth), sl = std::sin(a_left / window_depth);
  const double cr = std::cos(a_right / window_depth), sr = std::sin(a_right / window_depth);
  const double pi = std::numbers::pi;
  const Doubles sign = {half_sin, -half_sin, half_sin, -half_sin};
  const Doubles offsets = {0.0, pi, 2.0 * pi, 3.0 * pi};
  Doubles left = {}, right = {};
  long n = 0;
  for (; n + 4 <= depth; n += 4) {
    const long il = midleft - n, ir = midright + n;
    const Doubles yl = {at(y, il), at(y, il - 1), at(y, il - 2), at(y, il - 3)};
    const Doubles yr = {at(y, ir), at(y, ir + 1), at(y, ir + 2), at(y, ir + 3)};
    Doubles c, s;
    std::memcpy(&c, cn + n, sizeof c);
    std::memcpy(&s, sn + n, sizeof s);
    const Doubles phase_l = (a_left + static_cast<double>(n) * pi) + offsets;
    const Doubles phase_r = (a_right + static_cast<double>(n) * pi) + offsets;
    left += yl * (sign / phase_l * (1.0 + (cl * c - sl * s)));
    right += yr * (sign / phase_r * (1.0 + (cr * c - sr * s)));
  }
  double total_l = (left[0] + left[1]) + (left[2] + left[3]);
  double total_r = (right[0] + right[1]) + (right[2] + right[3]);
  for (; n < depth; ++n) {
    const double sign_n = (n % 2 == 0) ? half_sin : -half_sin;
    const double phase_l = a_left + static_cast<double>(n) * pi;
    const double phase_r = a_right + static_cast<double>(n) * pi;
    total_l += at(y, midleft - n) * (sign_n / phase_l * (1.0 + (cl * cn[n] - sl * sn[n])));
    total_r += at(y, midright + n) * (sign_n / phase_r * (1.0 + (cr * cn[n] - sr * sn[n])));
  }
  return total_l + total_r;
}

}  // namespace

JALI_WIDE_VECTOR_CLONES double interpolate_sinc(std::span<const double> y, double x, int max_depth) noexcept {
  const long n = static_cast<long>(y.size());
  if (n < 1) return std::numeric_limits<double>::quiet_NaN();
  if (x < 1.0) return at(y, 1);
  if (x > static_cast<double>(n)) return at(y, n);
  const long midleft = static_cast<long>(std::floor(x));
  const long midright = midleft + 1;
  if (x == static_cast<double>(midleft)) return at(y, midleft);
  long depth = std::min<long>({max_depth, midright - 1, n - midleft});
  if (depth <= 0) return at(y, std::lround(x));
  if (depth == 1) return at(y, midleft) + (x - midleft) * (at(y, midright) - at(y, midleft));
  if (depth == 2) {
    const double yl = at(y, midleft), yr = at(y, midright);
    const double dyl = 0.5 * (yr - at(y, midleft - 1)), dyr = 0.5 * (at(y, midright + 1) - yl);
    const double fil = x - midleft, fir = midright - x;
    return yl * fir + yr * fil -
           fil * fir * (0.5 * (dyr - dyl) + (fil - 0.5) * (dyl + dyr - 2.0 * (yr - yl)));
  }
  const double window_depth = static_cast<double>(depth) + 0.5;
  const double pi = std::numbers::pi;
  double sin_step, cos_step;
  if (depth <= StepTable::kMaxDepth) {
    sin_step = step_table().sin_step[depth];
    cos_step = step_table().cos_step[depth];
  } else {
    const double step = pi / window_depth;
    sin_step = std::sin(step);
    cos_step = std::cos(step);
  }
  const double half_sin = 0.5 * std::sin(pi * (x - midleft));
  if (depth <= WindowTable::kMaxDepth)
    return table_sum(y, midleft, midright, depth, pi * (x - midleft), pi * (midright - x), half_sin, window_depth);
  // The two halves advance together: two independent recurrences keep the pipeline busy.
  HalfSum left(midleft, pi * (x - midleft), half_sin, window_depth);
  HalfSum right(midright, pi * (midright - x), half_sin, window_depth);
  for (long n = 0; n < depth; ++n) {
    left.add(y, -1, sin_step, cos_step);
    right.add(y, +1, sin_step, cos_step);
  }
  return left.sum + right.sum;
}

RefinedPeak improve_maximum(std::span<const double> y, int ixmid, int max_depth) noexcept {
  const int n = static_cast<int>(y.size());
  if (ixmid <= 1) return {1.0, y[0]};
  if (ixmid >= n) return {static_cast<double>(n), y[static_cast<std::size_t>(n - 1)]};
  auto f = [&](double x) { return -interpolate_sinc(y, x, max_depth); };

  // Brent's minimisation on [a, b] (golden section with parabolic steps), tolerance 1e-10
  // in the form of Forsythe, Malcolm & Moler's fmin, which Praat's NUMminimize_brent
  // follows: tol1 = sqrt(machine epsilon) |x| + tol / 3 (~4e-6 samples at these lags).
  constexpr double tol = 1e-10;
  const double eps = std::sqrt(std::numeric_limits<double>::epsilon());
  const double golden = 0.5 * (3.0 - std::sqrt(5.0));
  double a = ixmid - 1.0, b = ixmid + 1.0;
  double x = a + golden * (b - a), w = x, v = x;
  double fx = f(x), fw = fx, fv = fx;
  double d = 0.0, e = 0.0;
  for (int iter = 0; iter < 60; ++iter) {
    const double xm = 0.5 * (a + b);
    const double tol1 = eps * std::fabs(x) + tol / 3.0, tol2 = 2.0 * tol1;
    if (std::fabs(x - xm) <= tol2 - 0.5 * (b - a)) break;
    bool golden_step = true;
    if (std::fabs(e) > tol1) {
      double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::fabs(q);
      const double etemp = e;
      e = d;
      if (std::fabs(p) < std::fabs(0.5 * q * etemp) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = xm >= x ? tol1 : -tol1;
        golden_step = false;
      }
    }
    if (golden_step) {
      e = (x >= xm ? a : b) - x;
      d = golden * e;
    }
    const double u = std::fabs(d) >= tol1 ? x + d : x + (d > 0.0 ? tol1 : -tol1);
    const double fu = f(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w; fv = fw;
      w = x; fw = fx;
      x = u; fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w; fv = fw;
        w = u; fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u; fv = fu;
      }
    }
  }
  return {x, -fx};
}

}  // namespace jali::analysis
