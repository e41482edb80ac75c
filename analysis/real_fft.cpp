#include "real_fft.h"

#include <kiss_fftr.h>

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

void RealFft::power_spectrum(std::span<const float> x, std::span<float> power, int first, int last) noexcept {
  const int half = n_ / 2;
  if (last < 0 || last > half) last = half;
  if (first < 0) first = 0;
  auto* bins = reinterpret_cast<kiss_fft_cpx*>(spectrum_.data());
  kiss_fftr(forward_.get(), x.data(), bins);
  for (int k = first; k <= last; ++k) {
    const kiss_fft_cpx c = bins[k];
    power[static_cast<std::size_t>(k)] = c.r * c.r + c.i * c.i;
  }
}

void RealFft::inverse_real_even(std::span<const float> p, std::span<float> y) noexcept {
  const int half = n_ / 2;
  auto* bins = reinterpret_cast<kiss_fft_cpx*>(spectrum_.data());
  for (int k = 0; k <= half; ++k) bins[k] = kiss_fft_cpx{p[static_cast<std::size_t>(k)], 0.0f};
  kiss_fftri(inverse_.get(), bins, y.data());
}

}  // namespace jali::analysis
