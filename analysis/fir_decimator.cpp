#include "fir_decimator.h"

#include "kaiser.h"
#include "lanes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace jali::analysis {

FirDecimator::FirDecimator(int factor) : factor_(factor < 1 ? 1 : factor) {
  if (factor_ == 1) {
    h_ = {1.0f};
    return;
  }
  // Kaiser's design formulas (Oppenheim & Schafer, Discrete-Time Signal Processing, 7.6):
  // A = 50 dB → beta = 0.1102 (A - 8.7); length = (A - 8) / (2.285 * transition width).
  // 50 dB: aliases of the 4-8 kHz band land >= 50 dB down, far below what moves an
  // autocorrelation peak (Praat's own voicing threshold is a 0.45 correlation).
  const double attenuation = 50.0;
  const double beta = 0.1102 * (attenuation - 8.7);
  const double pass = 0.34 / factor_, stop = 0.5 / factor_;  // cycles per input sample
  const double width = 2.0 * std::numbers::pi * (stop - pass);
  int length = static_cast<int>(std::ceil((attenuation - 8.0) / (2.285 * width))) + 1;
  if ((length - factor_) % 2 != 0) ++length;  // L = D (mod 2): output centred on a sample time
  const double cutoff = 0.5 * (pass + stop);
  const double centre = 0.5 * (length - 1);
  const double i0_beta = bessel_i0(beta);
  h_.resize(static_cast<std::size_t>(length));
  double sum = 0.0;
  for (int i = 0; i < length; ++i) {
    const double u = i - centre;
    const double sinc = u == 0.0 ? 2.0 * cutoff
                                 : std::sin(2.0 * std::numbers::pi * cutoff * u) / (std::numbers::pi * u);
    const double r = u / centre;
    const double w = bessel_i0(beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / i0_beta;
    h_[static_cast<std::size_t>(i)] = static_cast<float>(sinc * w);
    sum += sinc * w;
  }
  for (float& v : h_) v = static_cast<float>(v / sum);  // unit gain at DC
}

JALI_WIDE_VECTOR_CLONES float FirDecimator::apply(std::span<const float> x) const noexcept {
  // Eight independent partial sums so the compiler can vectorise without reassociating.
  float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  const std::size_t n = h_.size();
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (std::size_t j = 0; j < 8; ++j) acc[j] += h_[i + j] * x[i + j];
  float tail = 0.0f;
  for (; i < n; ++i) tail += h_[i] * x[i];
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7])) + tail;
}

JALI_WIDE_VECTOR_CLONES void FirDecimator::apply(std::span<const float> x, int count, float* out) const noexcept {
  // Eight (then four) outputs at a time: each keeps apply()'s eight partial sums (one
  // 8-float vector, lane j = acc[j]) in the same order, so its value is the same; the sums
  // are independent, so their additions overlap instead of waiting on each other (eight
  // chains keep both vector adders busy, four leave them idle half the time).
  using Eight = float __attribute__((vector_size(32)));
  // (by reference: an 8-float vector returned by value would change the ABI without AVX)
  const auto load8 = [](Eight& v, const float* p) { std::memcpy(&v, p, sizeof v); };
  const std::size_t n = h_.size();
  const std::size_t D = static_cast<std::size_t>(factor_);
  const auto finish = [&](const Eight& a, const float* xk) {
    float tail = 0.0f;
    for (std::size_t t = n - n % 8; t < n; ++t) tail += h_[t] * xk[t];
    return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7])) + tail;
  };
  int o = 0;
  for (; o + 8 <= count; o += 8) {
    const float* x0 = x.data() + static_cast<std::size_t>(o) * D;
    const float *x1 = x0 + D, *x2 = x1 + D, *x3 = x2 + D, *x4 = x3 + D, *x5 = x4 + D, *x6 = x5 + D, *x7 = x6 + D;
    Eight a0 = {}, a1 = {}, a2 = {}, a3 = {}, a4 = {}, a5 = {}, a6 = {}, a7 = {};
    for (std::size_t i = 0; i + 8 <= n; i += 8) {
      Eight h, v;
      load8(h, h_.data() + i);
      load8(v, x0 + i);
      a0 += h * v;
      load8(v, x1 + i);
      a1 += h * v;
      load8(v, x2 + i);
      a2 += h * v;
      load8(v, x3 + i);
      a3 += h * v;
      load8(v, x4 + i);
      a4 += h * v;
      load8(v, x5 + i);
      a5 += h * v;
      load8(v, x6 + i);
      a6 += h * v;
      load8(v, x7 + i);
      a7 += h * v;
    }
    out[o] = finish(a0, x0);
    out[o + 1] = finish(a1, x1);
    out[o + 2] = finish(a2, x2);
    out[o + 3] = finish(a3, x3);
    out[o + 4] = finish(a4, x4);
    out[o + 5] = finish(a5, x5);
    out[o + 6] = finish(a6, x6);
    out[o + 7] = finish(a7, x7);
  }
  for (; o + 4 <= count; o += 4) {
    const float* x0 = x.data() + static_cast<std::size_t>(o) * D;
    const float *x1 = x0 + D, *x2 = x1 + D, *x3 = x2 + D;
    Eight a0 = {}, a1 = {}, a2 = {}, a3 = {};
    for (std::size_t i = 0; i + 8 <= n; i += 8) {
      Eight h, v0, v1, v2, v3;
      load8(h, h_.data() + i);
      load8(v0, x0 + i);
      load8(v1, x1 + i);
      load8(v2, x2 + i);
      load8(v3, x3 + i);
      a0 += h * v0;
      a1 += h * v1;
      a2 += h * v2;
      a3 += h * v3;
    }
    out[o] = finish(a0, x0);
    out[o + 1] = finish(a1, x1);
    out[o + 2] = finish(a2, x2);
    out[o + 3] = finish(a3, x3);
  }
  for (; o < count; ++o) out[o] = apply(x.subspan(static_cast<std::size_t>(o) * D, n));
}

}  // namespace jali::analysis
