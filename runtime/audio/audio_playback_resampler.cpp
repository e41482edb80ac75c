#include "runtime/audio/audio_playback_resampler.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace jali {

std::vector<float> resample_clip(std::span<const float> in, int in_rate, int out_rate) {
  if (in_rate <= 0 || out_rate <= 0) throw std::invalid_argument("resample_clip: rates must be positive");
  if (in_rate == out_rate) return {in.begin(), in.end()};
  const double step = static_cast<double>(in_rate) / out_rate;  // input samples per output sample
  // Cutoff relative to the input rate: below both Nyquist frequencies, with a transition band.
  const double fc = 0.95 * std::min(1.0, static_cast<double>(out_rate) / in_rate);
  constexpr int kZeroCrossings = 16;
  const double half_width = kZeroCrossings / fc;  // in input samples
  const auto n_out = static_cast<std::size_t>(std::llround(static_cast<double>(in.size()) / step));
  std::vector<float> out(n_out);
  const auto n_in = static_cast<long long>(in.size());
  for (std::size_t j = 0; j < n_out; ++j) {
    const double t = static_cast<double>(j) * step;
    const auto lo = std::max<long long>(0, static_cast<long long>(std::ceil(t - half_width)));
    const auto hi = std::min<long long>(n_in - 1, static_cast<long long>(std::floor(t + half_width)));
    double acc = 0.0;
    for (long long i = lo; i <= hi; ++i) {
      const double x = t - static_cast<double>(i);
      const double arg = std::numbers::pi * fc * x;
      const double sinc = std::abs(x) < 1e-12 ? 1.0 : std::sin(arg) / arg;
      const double u = x / half_width;  // -1..1
      const double w = 0.42 + 0.5 * std::cos(std::numbers::pi * u) + 0.08 * std::cos(2.0 * std::numbers::pi * u);
      acc += in[static_cast<std::size_t>(i)] * fc * sinc * w;
    }
    out[j] = static_cast<float>(acc);
  }
  return out;
}

}  // namespace jali
