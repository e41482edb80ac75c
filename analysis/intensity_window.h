#pragma once
// Praat's intensity measure (fon/Sound_to_Intensity.cpp): the mean-subtracted signal,
// squared, averaged under a Kaiser window of physical length 6.4 / minimum_pitch
// (beta = 2 pi^2 + 0.5, effective length ~3.2 / minimum_pitch), divided by the
// auditory threshold (2e-5 Pa)^2 and expressed in dB; -300 dB below 1e-30.
// For 100 Hz: 64 ms window. This is the window; StreamingIntensity sums a stream's frames
// under it. Constructed once; reading it is noexcept.
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/shared_table.h"

namespace jali::analysis {

class IntensityWindow {
 public:
  IntensityWindow() = default;
  IntensityWindow(double sample_rate, double minimum_pitch_hz);

  // Samples each side of the centre sample (Praat: halfWindowSamples).
  int half() const noexcept { return half_; }
  double half_seconds() const noexcept { return half_seconds_; }
  // Kaiser weight at u = offset / half window duration, u in [-1, 1] (0 outside).
  double weight(double u) const noexcept;
  // The tabulated weight `offset` samples from the centre (0 beyond the window).
  double weight_at_sample(std::int64_t offset) const noexcept {
    return offset < -half_ || offset > half_ ? 0.0 : w_[static_cast<std::size_t>(offset + half_)];
  }

  // The weights of the whole window, 2*half()+1 of them, centre at half().
  std::span<const float> weights() const noexcept { return w_.span(); }
  // cumulative_weights()[i] = sum of weights()[0 .. i) in double, 2*half()+2 of them.
  std::span<const double> cumulative_weights() const noexcept { return cumulative_.span(); }

  // Swaps the tables for `tables`' equal ones (construction time; values unchanged).
  void share_tables(TableInterner& tables);

 private:
  int half_ = 0;
  double half_seconds_ = 0.0;
  double beta_ = 0.0, i0_beta_ = 1.0;
  SharedTable<float> w_;
  SharedTable<double> cumulative_;
};

// dB re (2e-5 Pa)^2, Praat's floor: -300 dB for power < 1e-30 (after dividing by 4e-10).
float power_to_db(double power) noexcept;

}  // namespace jali::analysis
