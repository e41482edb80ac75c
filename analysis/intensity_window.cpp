#include "intensity_window.h"

#include "kaiser.h"

#include <cmath>
#include <numbers>

namespace jali::analysis {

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
  std::vector<double> cumulative(w.size() + 1, 0.0);
  for (std::size_t i = 0; i < w.size(); ++i) cumulative[i + 1] = cumulative[i] + w[i];
  w_ = SharedTable<float>(std::move(w));
  cumulative_ = SharedTable<double>(std::move(cumulative));
}

void IntensityWindow::share_tables(TableInterner& tables) {
  w_ = tables.intern(w_);
  cumulative_ = tables.intern(cumulative_);
}

double IntensityWindow::weight(double u) const noexcept {
  const double root = 1.0 - u * u;
  // Normalised by I0(beta) so the weights are <= 1 (the ratio below is unchanged).
  return root <= 0.0 ? 0.0 : bessel_i0(beta_ * std::sqrt(root)) / i0_beta_;
}

}  // namespace jali::analysis
