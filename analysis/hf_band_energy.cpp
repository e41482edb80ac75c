#include "hf_band_energy.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "lanes.h"

namespace jali::analysis {

namespace {
// Praat's Spectrum_passHannBand: amplitude factor 0 outside [low - s, high + s], raised
// cosine over [low - s, low + s] and [high - s, high + s], 1 in between.
double hann_band(double f, double low, double high, double s) {
  if (f < low - s || f > high + s) return 0.0;
  if (s > 0.0 && f < low + s) return 0.5 - 0.5 * std::cos(std::numbers::pi * (f - (low - s)) / (2.0 * s));
  if (s > 0.0 && f > high - s) return 0.5 + 0.5 * std::cos(std::numbers::pi * (f - (high - s)) / (2.0 * s));
  return 1.0;
}
}  // namespace

HfBandEnergy::HfBandEnergy(double sample_rate, int length, int taper, double low_hz, double high_hz,
                           double smoothing_hz)
    : nfft_(length), taper_(taper) {
  const int n = nfft_;
  std::vector<float> window(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double w = 1.0;
    if (i < taper_) w = std::sin(0.5 * std::numbers::pi * (i + 0.5) / taper_);
    if (i >= n - taper_) w = std::cos(0.5 * std::numbers::pi * (i - (n - taper_) + 0.5) / taper_);
    window[static_cast<std::size_t>(i)] = static_cast<float>(w);
  }
  window_ = SharedTable<float>(std::move(window));
  std::vector<float> gain(static_cast<std::size_t>(nfft_ / 2 + 1));
  for (int k = 0; k <= nfft_ / 2; ++k) {
    const double f = k * sample_rate / nfft_;
    const double a = hann_band(f, low_hz, high_hz, smoothing_hz);
    // Parseval for a real signal: sum x^2 = (|X0|^2 + 2 sum |Xk|^2 + |X_{N/2}|^2) / N.
    const double parseval = (k == 0 || k == nfft_ / 2) ? 1.0 : 2.0;
    gain[static_cast<std::size_t>(k)] = static_cast<float>(a * a * parseval / nfft_);
  }
  gain_ = SharedTable<float>(std::move(gain));
  first_bin_ = 0;
  while (first_bin_ <= nfft_ / 2 && gain_[static_cast<std::size_t>(first_bin_)] == 0.0f) ++first_bin_;
  last_bin_ = nfft_ / 2;
  while (last_bin_ >= first_bin_ && gain_[static_cast<std::size_t>(last_bin_)] == 0.0f) --last_bin_;
  fft_ = RealFft(nfft_);
}

void HfBandEnergy::share_tables(TableInterner& tables) {
  window_ = tables.intern(window_);
  gain_ = tables.intern(gain_);
  fft_.share_tables(tables);
}

namespace {

// True when every one of the n samples is zero (+0 or -0), eight at a time (n % 8 == 0 is
// not required: the rest goes one by one).
JALI_WIDE_VECTOR_CLONES bool all_zero(const float* x, std::size_t n) noexcept {
  using Eight = float __attribute__((vector_size(32)));
  using EightMask = int __attribute__((vector_size(32)));
  EightMask any = {};
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    Eight v;
    std::memcpy(&v, x + i, sizeof v);
    any |= v != 0.0f;
  }
  bool zero = true;
  for (int j = 0; j < 8; ++j) zero = zero && any[j] == 0;
  for (; i < n; ++i) zero = zero && x[i] == 0.0f;
  return zero;
}

// frame[i] = x[i] * window[i] for i < n (separate arrays: vectorised).
JALI_WIDE_VECTOR_CLONES void apply_taper(const float* __restrict x, const float* __restrict window, float* __restrict frame,
                                         std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) frame[i] = x[i] * window[i];
}

}  // namespace

double HfBandEnergy::energy(std::span<const float> x) noexcept {
  const std::size_t n = window_.size(), t = static_cast<std::size_t>(taper_);
  if (all_zero(x.data(), n)) return 0.0;  // digital silence (stop closures, padding): no FFT needed
  // Only the bins where the band mask is non-zero contribute.
  if (last_bin_ < first_bin_) return 0.0;
  // Scratch on the stack, which stays in the cache from one stream to the next (n is at most
  // RealFft::kMaxSize).
  alignas(32) float frame[RealFft::kMaxSize];
  alignas(32) float power[RealFft::kMaxSize / 2 + 1];
  // The window is 1 between the tapers: only the tapers need multiplying.
  apply_taper(x.data(), window_.data(), frame, t);
  std::copy(x.begin() + static_cast<std::ptrdiff_t>(t), x.begin() + static_cast<std::ptrdiff_t>(n - t), frame + t);
  apply_taper(x.data() + (n - t), window_.data() + (n - t), frame + (n - t), t);
  fft_.power_spectrum(std::span<const float>(frame, n), std::span<float>(power, n / 2 + 1), first_bin_, last_bin_);
  double e = 0.0;
  for (int k = first_bin_; k <= last_bin_; ++k)
    e += static_cast<double>(gain_[static_cast<std::size_t>(k)]) * power[k];
  return e;
}

}  // namespace jali::analysis
