#pragma once
// The real-input FFT behind the analysis's two spectra (pitch autocorrelation, high-band
// energy): KissFFT's real transform (kiss_fftr), wrapped for the two things we ask of it.
// Setup allocates (constructor only); the transforms are noexcept and allocation-free.
//
// Sizes: any even n (the analysis uses 2 * 2^a * 3^b, 256 .. 768, which KissFFT factors into
// its fast radix 4/2/3 butterflies).
#include <memory>
#include <span>
#include <vector>

struct kiss_fftr_state;

namespace jali::analysis {

class RealFft {
 public:
  RealFft() = default;
  // n even and >= 2; throws std::invalid_argument otherwise.
  explicit RealFft(int n);

  int size() const noexcept { return n_; }
  // power[k] = |X_k|^2 for k in [first, last] (default: all of 0 .. n/2), X = DFT of the
  // n samples x (no scaling). Other entries of power are not written.
  void power_spectrum(std::span<const float> x, std::span<float> power, int first = 0, int last = -1) noexcept;
  // y_t = sum over k = 0..n-1 of p_k exp(+2 pi i k t / n) (no 1/n), t = 0..n-1, for the
  // real even spectrum given by p[0 .. n/2]: the inverse of a power spectrum is the
  // (circular) autocorrelation, times n.
  void inverse_real_even(std::span<const float> p, std::span<float> y) noexcept;

 private:
  struct FreeKiss {
    void operator()(kiss_fftr_state* cfg) const noexcept;
  };
  int n_ = 0;
  std::unique_ptr<kiss_fftr_state, FreeKiss> forward_, inverse_;
  std::vector<float> spectrum_;  // n/2 + 1 interleaved (re, im) pairs, kiss_fft_cpx layout
};

}  // namespace jali::analysis
