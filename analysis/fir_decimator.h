#pragma once
// Low-pass filter + decimation by an integer factor D for the pitch analysis: a
// linear-phase windowed-sinc FIR (Kaiser window), evaluated only at the kept samples
// (polyphase by construction: one dot product per output sample).
//
// Output sample m stands for the same time as a Praat sample of the decimated sound:
// its centre is (m + 0.5) * D / fs. With a filter of L taps (L = D mod 2) it is
//   y[m] = sum_i h[i] * x[first_input(m) + i],  first_input(m) = D*m + (D-1)/2 - (L-1)/2.
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/shared_table.h"

namespace jali::analysis {

class FirDecimator {
 public:
  FirDecimator() = default;
  // factor >= 1; factor 1 is the identity (one tap). Pass band up to 0.34 fs/D, stop band
  // from 0.5 fs/D with >= 50 dB attenuation: no aliasing below the new Nyquist frequency.
  explicit FirDecimator(int factor);

  int factor() const noexcept { return factor_; }
  int taps() const noexcept { return static_cast<int>(h_.size()); }
  std::int64_t first_input(std::int64_t m) const noexcept {
    return factor_ * m + (factor_ - 1) / 2 - (taps() - 1) / 2;
  }
  // x must hold taps() samples starting at first_input(m).
  float apply(std::span<const float> x) const noexcept;
  // count consecutive outputs m0 .. m0 + count - 1 into out (the same values as apply());
  // x must hold factor() * (count - 1) + taps() samples starting at first_input(m0).
  void apply(std::span<const float> x, int count, float* out) const noexcept;

  // Swaps the tables for `tables`' equal ones (construction time; values unchanged).
  void share_tables(TableInterner& tables);

 private:
  int factor_ = 1;
  SharedTable<float> h_;
};

}  // namespace jali::analysis
