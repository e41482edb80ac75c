#include "intensity_window.h"

#include "kaiser.h"
#include "lanes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace jali::analysis {

namespace {

// Eight float lanes per pass, folded into double every 256 samples, so the compiler
// vectorises without reassociating a reduction.
constexpr int kLanes = 8, kFold = 256;

// The fold blocks (256 samples each, from lo) are independent until they are added into
// the double sum, one after the other. Whole blocks go four at a time, one 8-lane
// accumulator each: four addition chains overlap instead of each addition waiting on the
// previous one, and every lane still adds the same samples in the same order, then folds
// in the same block order, so the result is the same bit for bit.
using Eight = float __attribute__((vector_size(32)));
constexpr int kBlocksTogether = 4;

[[gnu::always_inline]] inline void load_eight(Eight& v, const float* p) noexcept { std::memcpy(&v, p, sizeof v); }

[[gnu::always_inline]] inline void fold_lanes(double& sum, const Eight& acc) noexcept {
  for (int j = 0; j < kLanes; ++j) sum += acc[j];
}

JALI_WIDE_VECTOR_CLONES double lane_sum(const float* xs, int lo, int hi) noexcept {
  double sum = 0.0;
  int i = lo;
  for (; i + kBlocksTogether * kFold <= hi; i += kBlocksTogether * kFold) {
    const float *x0 = xs + i, *x1 = x0 + kFold, *x2 = x1 + kFold, *x3 = x2 + kFold;
    Eight a0 = {}, a1 = {}, a2 = {}, a3 = {};
    for (int k = 0; k < kFold; k += kLanes) {
      Eight v0, v1, v2, v3;
      load_eight(v0, x0 + k);
      load_eight(v1, x1 + k);
      load_eight(v2, x2 + k);
      load_eight(v3, x3 + k);
      a0 += v0;
      a1 += v1;
      a2 += v2;
      a3 += v3;
    }
    fold_lanes(sum, a0);
    fold_lanes(sum, a1);
    fold_lanes(sum, a2);
    fold_lanes(sum, a3);
  }
  while (i < hi) {
    const int stop = std::min(hi, i + kFold);
    float acc[kLanes] = {};
    for (; i + kLanes <= stop; i += kLanes)
      for (int j = 0; j < kLanes; ++j) acc[j] += xs[i + j];
    for (; i < stop; ++i) acc[0] += xs[i];
    for (int j = 0; j < kLanes; ++j) sum += acc[j];
  }
  return sum;
}

// sum of w (x - m)^2 over [lo, hi), each term as (w d) d with d = x - m
JALI_WIDE_VECTOR_CLONES double lane_weighted_squares(const float* xs, const float* ws, float m, int lo, int hi) noexcept {
  double sum = 0.0;
  int i = lo;
  for (; i + kBlocksTogether * kFold <= hi; i += kBlocksTogether * kFold) {
    const float *x0 = xs + i, *x1 = x0 + kFold, *x2 = x1 + kFold, *x3 = x2 + kFold;
    const float *w0 = ws + i, *w1 = w0 + kFold, *w2 = w1 + kFold, *w3 = w2 + kFold;
    Eight a0 = {}, a1 = {}, a2 = {}, a3 = {};
    for (int k = 0; k < kFold; k += kLanes) {
      Eight x, w, d;
      load_eight(x, x0 + k);
      load_eight(w, w0 + k);
      d = x - m;
      a0 += w * d * d;
      load_eight(x, x1 + k);
      load_eight(w, w1 + k);
      d = x - m;
      a1 += w * d * d;
      load_eight(x, x2 + k);
      load_eight(w, w2 + k);
      d = x - m;
      a2 += w * d * d;
      load_eight(x, x3 + k);
      load_eight(w, w3 + k);
      d = x - m;
      a3 += w * d * d;
    }
    fold_lanes(sum, a0);
    fold_lanes(sum, a1);
    fold_lanes(sum, a2);
    fold_lanes(sum, a3);
  }
  while (i < hi) {
    const int stop = std::min(hi, i + kFold);
    float acc[kLanes] = {};
    for (; i + kLanes <= stop; i += kLanes)
      for (int j = 0; j < kLanes; ++j) {
        const float d = xs[i + j] - m;
        acc[j] += ws[i + j] * d * d;
      }
    for (; i < stop; ++i) {
      const float d = xs[i] - m;
      acc[0] += ws[i] * d * d;
    }
    for (int j = 0; j < kLanes; ++j) sum += acc[j];
  }
  return sum;
}

}  // namespace

float power_to_db(double power) noexcept {
  const double p = power / 4e-10;
  return p < 1e-30 ? -300.0f : static_cast<float>(10.0 * std::log10(p));
}

IntensityWindow::IntensityWindow(double sample_rate, double minimum_pitch_hz) {
  const double window_duration = 6.4 / minimum_pitch_hz;
  half_seconds_ = 0.5 * window_duration;
  half_ = static_cast<int>(std::floor(half_seconds_ * sample_rate));
  beta_ = 2.0 * std::numbers::pi * std::numbers::pi + 0.5;
  i0_beta_ = bessel_i0(beta_);
  std::vector<float> w(static_cast<std::size_t>(2 * half_ + 1));
  // The window is symmetric (u and -u give the same weight bit for bit): evaluate the
  // Bessel series for one half only.
  for (int i = 0; i <= half_; ++i) {
    const auto v = static_cast<float>(weight(i / sample_rate / half_seconds_));
    w[static_cast<std::size_t>(half_ + i)] = v;
    w[static_cast<std::size_t>(half_ - i)] = v;
  }
  w_ = SharedTable<float>(std::move(w));
  full_lane_sum_w_ = lane_sum(w_.data(), 0, 2 * half_ + 1);
}

void IntensityWindow::share_tables(TableInterner& tables) { w_ = tables.intern(w_); }

double IntensityWindow::weight(double u) const noexcept {
  const double root = 1.0 - u * u;
  // Normalised by I0(beta) so the weights are <= 1 (the ratio below is unchanged).
  return root <= 0.0 ? 0.0 : bessel_i0(beta_ * std::sqrt(root)) / i0_beta_;
}

double IntensityWindow::power(std::span<const float> x, int lo, int hi) const noexcept {
  lo = std::max(lo, 0);
  hi = std::min(hi, 2 * half_ + 1);
  if (hi <= lo) return 0.0;
  // Two passes (mean, then the weighted squares of the deviations) so a large DC offset
  // cannot cancel digits. The sum of the weights of the whole window is computed once
  // (by the same lane sum, so the value is the same).
  const double sum_x = lane_sum(x.data(), lo, hi);
  const float m = static_cast<float>(sum_x / (hi - lo));
  const double sum_wd2 = lane_weighted_squares(x.data(), w_.data(), m, lo, hi);
  const double sum_w = lo == 0 && hi == 2 * half_ + 1 ? full_lane_sum_w_ : lane_sum(w_.data(), lo, hi);
  return sum_w > 0.0 ? sum_wd2 / sum_w : 0.0;
}

}  // namespace jali::analysis
