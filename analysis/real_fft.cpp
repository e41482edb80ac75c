#include "real_fft.h"

#include <kiss_fftr.h>

#include "lanes.h"

#include <cstring>
#include <stdexcept>
#include <string>

namespace jali::analysis {

static_assert(sizeof(kiss_fft_cpx) == 2 * sizeof(float), "kiss_fft_scalar must be float");

void RealFft::FreeKiss::operator()(kiss_fftr_state* cfg) const noexcept { kiss_fftr_free(cfg); }

RealFft::RealFft(int n) : n_(n) {
  if (n < 2 || n % 2 != 0) throw std::invalid_argument("RealFft: size " + std::to_string(n) + " is not even");
  forward_.reset(kiss_fftr_alloc(n, 0, nullptr, nullptr));
  inverse_.reset(kiss_fftr_alloc(n, 1, nullptr, nullptr));
  if (!forward_ || !inverse_) throw std::invalid_argument("RealFft: KissFFT refused size " + std::to_string(n));
  spectrum_.assign(static_cast<std::size_t>(n + 2), 0.0f);
}

namespace {

using Eight = float __attribute__((vector_size(32)));
#if !defined(__clang__)
using EightIndex = int __attribute__((vector_size(32)));
#endif

// power[k] = re_k re_k + im_k im_k for k in [first, last], from interleaved (re, im) pairs:
// eight bins at a time (two loads split into real and imaginary parts), each bin by the
// same two products and one sum as one at a time, so the values are the same.
JALI_WIDE_VECTOR_CLONES void squared_magnitudes(const float* pairs, float* power, int first, int last) noexcept {
  int k = first;
  for (; k + 8 <= last + 1; k += 8) {
    Eight a, b;
    std::memcpy(&a, pairs + 2 * k, sizeof a);
    std::memcpy(&b, pairs + 2 * k + 8, sizeof b);
#if defined(__clang__)
    const Eight re = __builtin_shufflevector(a, b, 0, 2, 4, 6, 8, 10, 12, 14);
    const Eight im = __builtin_shufflevector(a, b, 1, 3, 5, 7, 9, 11, 13, 15);
#else
    const Eight re = __builtin_shuffle(a, b, EightIndex{0, 2, 4, 6, 8, 10, 12, 14});
    const Eight im = __builtin_shuffle(a, b, EightIndex{1, 3, 5, 7, 9, 11, 13, 15});
#endif
    const Eight p = re * re + im * im;
    std::memcpy(power + k, &p, sizeof p);
  }
  for (; k <= last; ++k) power[k] = pairs[2 * k] * pairs[2 * k] + pairs[2 * k + 1] * pairs[2 * k + 1];
}

// pairs[2k] = p[k], pairs[2k + 1] = 0 for k in [0, count).
JALI_WIDE_VECTOR_CLONES void real_to_pairs(const float* __restrict p, float* __restrict pairs, int count) noexcept {
  for (int k = 0; k < count; ++k) {
    pairs[2 * k] = p[k];
    pairs[2 * k + 1] = 0.0f;
  }
}

}  // namespace

void RealFft::power_spectrum(std::span<const float> x, std::span<float> power, int first, int last) noexcept {
  const int half = n_ / 2;
  if (last < 0 || last > half) last = half;
  if (first < 0) first = 0;
  auto* bins = reinterpret_cast<kiss_fft_cpx*>(spectrum_.data());
  kiss_fftr(forward_.get(), x.data(), bins);
  squared_magnitudes(spectrum_.data(), power.data(), first, last);
}

void RealFft::inverse_real_even(std::span<const float> p, std::span<float> y) noexcept {
  const int half = n_ / 2;
  auto* bins = reinterpret_cast<kiss_fft_cpx*>(spectrum_.data());
  real_to_pairs(p.data(), spectrum_.data(), half + 1);
  kiss_fftri(inverse_.get(), bins, y.data());
}

}  // namespace jali::analysis
