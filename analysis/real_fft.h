#pragma once
// The real-input FFT behind the analysis's two spectra (pitch autocorrelation, high-band
// energy): KissFFT's complex transform of n/2 points, split into the real transform by
// kiss_fftr's steps. The values agree with kiss_fftr's to float rounding, not to the bit:
// Debian builds KissFFT with -ffast-math, so its own rounding order is the compiler's
// (tests/analysis/real_fft_test.cpp).
//
// Why not kiss_fftr itself: its setup holds the scratch buffer every call writes, so each
// stream needs its own setup, and a worker that serves hundreds of streams in turn finds each
// one's twiddles and scratch out of the cache. Here a setup is immutable bytes (KissFFT lays
// its complex setup out, pointer-free, in memory the caller gives it), shared between streams
// like the windows (share_tables), and the scratch is on the caller's stack, which stays hot.
//
// Sizes: even n <= kMaxSize whose half KissFFT factors into its radix 2/3/4/5 butterflies (the
// analysis uses 2 * 2^a * 3^b, 256 .. 2048); other factors make KissFFT allocate per call.
// Setup allocates (constructor only); the transforms are noexcept and allocation-free.
#include <span>

#include "analysis/shared_table.h"

namespace jali::analysis {

class RealFft {
 public:
  // The scratch is n floats on the stack: 16 kB at most (the high band at 192 kHz uses 2048).
  static constexpr int kMaxSize = 4096;

  RealFft() = default;
  // n even, 2 <= n <= kMaxSize; throws std::invalid_argument otherwise.
  explicit RealFft(int n);

  int size() const noexcept { return n_; }
  // power[k] = |X_k|^2 for k in [first, last] (default: all of 0 .. n/2), X = DFT of the
  // n samples x (no scaling). Other entries of power are not written.
  void power_spectrum(std::span<const float> x, std::span<float> power, int first = 0, int last = -1) const noexcept;
  // y_t = sum over k = 0..n-1 of p_k exp(+2 pi i k t / n) (no 1/n), t = 0..n-1, for the
  // real even spectrum given by p[0 .. n/2]: the inverse of a power spectrum is the
  // (circular) autocorrelation, times n.
  void inverse_real_even(std::span<const float> p, std::span<float> y) const noexcept;

  // Swaps the setups for `tables`' equal ones (construction time; values unchanged).
  void share_tables(TableInterner& tables);

 private:
  int n_ = 0;
  SharedTable<float> forward_, inverse_;  // KissFFT setups of the n/2-point complex transform, as bytes
  // The split's twiddles exp(-+i pi (k / (n/2) + 1/2)), k = 1 .. n/4, as (re, im) pairs.
  SharedTable<float> split_forward_, split_inverse_;
};

}  // namespace jali::analysis
