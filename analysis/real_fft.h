#pragma once
// A real-input FFT for the two spectra the analysis needs (pitch autocorrelation, high-band
// energy), written for speed at the sizes used: n = 2 * 2^a * 3^b (256 .. 768).
//
// The n real samples are packed into n/2 complex ones (even + i odd) and transformed by a
// mixed-radix (4, 2, 3) Stockham FFT on separate real/imaginary arrays; every stage after
// the first works on runs of 4 or more consecutive values, done 4 at a time with compiler
// vector types (SSE/NEON, or plain scalar code where there are none). About 3x faster
// than KissFFT's float real transform at these sizes; same float precision.
//
// Allocation in the constructor only; the transforms are noexcept.
#include <span>
#include <vector>

namespace jali::analysis {

class RealFft {
 public:
  RealFft() = default;
  // n even, n/2 a product of 2s and 3s; throws std::invalid_argument otherwise.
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
  struct Stage {
    int radix = 4, m = 1, s = 1;  // m butterflies per sequence, s interleaved sequences
    std::size_t twiddles = 0;     // offset of this stage's (radix - 1) * m twiddles
    bool first4 = false;          // radix-4 first stage done four butterflies at a time
  };
  // Forward complex DFT of the n/2 values (re, im), in place in the sense that the result
  // is returned as pointers into the work buffers.
  void complex_forward(float* re, float* im, const float** out_re, const float** out_im) noexcept;

  int n_ = 0, half_ = 0;
  std::vector<Stage> stages_;
  std::vector<float> tw_re_, tw_im_;    // stage twiddles
  std::vector<float> rot_re_, rot_im_;  // exp(-2 pi i k / n), k = 0..n/2, for the real packing
  std::vector<float> a_re_, a_im_, b_re_, b_im_;
};

}  // namespace jali::analysis
