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
    h_ = SharedTable<float>({1.0f});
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
  std::vector<float> h(static_cast<std::size_t>(length));
  double sum = 0.0;
  for (int i = 0; i < length; ++i) {
    const double u = i - centre;
    const double sinc = u == 0.0 ? 2.0 * cutoff
                                 : std::sin(2.0 * std::numbers::pi * cutoff * u) / (std::numbers::pi * u);
    const double r = u / centre;
    const double w = bessel_i0(beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / i0_beta;
    h[static_cast<std::size_t>(i)] = static_cast<float>(sinc * w);
    sum += sinc * w;
  }
  for (float& v : h) v = static_cast<float>(v / sum);  // unit gain at DC
  h_ = SharedTable<float>(std::move(h));
}

void FirDecimator::share_tables(TableInterner& tables) { h_ = tables.intern(h_); }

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
  // K outputs whose inputs start D samples apart, each in its own accumulator.
  const auto block = [&]<int K>(int o) __attribute__((always_inline)) {
    const float* x0 = x.data() + static_cast<std::size_t>(o) * D;
    Eight a[K] = {};
    for (std::size_t i = 0; i + 8 <= n; i += 8) {
      Eight h;
      load8(h, h_.data() + i);
#pragma GCC unroll 8
      for (int k = 0; k < K; ++k) {
        Eight v;
        load8(v, x0 + static_cast<std::size_t>(k) * D + i);
        a[k] += h * v;
      }
    }
    for (int k = 0; k < K; ++k) out[o + k] = finish(a[k], x0 + static_cast<std::size_t>(k) * D);
  };
  int o = 0;
  for (; o + 8 <= count; o += 8) block.template operator()<8>(o);
  for (; o + 4 <= count; o += 4) block.template operator()<4>(o);
  for (; o < count; ++o) out[o] = apply(x.subspan(static_cast<std::size_t>(o) * D, n));
}

}  // namespace jali::analysis
