#include "real_fft.h"

#include <kiss_fft.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace jali::analysis {

static_assert(sizeof(kiss_fft_cpx) == 2 * sizeof(float), "kiss_fft_scalar must be float");

namespace {

// KissFFT's setup of the m-point complex transform, laid out in a float table.
SharedTable<float> complex_setup(int m, bool inverse) {
  std::size_t bytes = 0;
  kiss_fft_alloc(m, inverse ? 1 : 0, nullptr, &bytes);  // asks for the size only
  std::vector<float> memory((bytes + sizeof(float) - 1) / sizeof(float), 0.0f);
  std::size_t have = memory.size() * sizeof(float);
  if (bytes == 0 || kiss_fft_alloc(m, inverse ? 1 : 0, memory.data(), &have) == nullptr)
    throw std::invalid_argument("RealFft: KissFFT refused size " + std::to_string(2 * m));
  return SharedTable<float>(std::move(memory));
}

// kiss_fftr's split twiddles for the m-point half transform, in the same double-precision
// angles rounded to float: exp(i phase), phase = -+pi ((k / m) + 1/2), k = 1 .. m/2.
SharedTable<float> split_twiddles(int m, bool inverse) {
  std::vector<float> pairs(static_cast<std::size_t>(2 * (m / 2)));
  for (int k = 1; k <= m / 2; ++k) {
    double phase = -std::numbers::pi * (static_cast<double>(k) / m + 0.5);
    if (inverse) phase = -phase;
    pairs[static_cast<std::size_t>(2 * (k - 1))] = static_cast<float>(std::cos(phase));
    pairs[static_cast<std::size_t>(2 * (k - 1) + 1)] = static_cast<float>(std::sin(phase));
  }
  return SharedTable<float>(std::move(pairs));
}

kiss_fft_cfg setup_of(const SharedTable<float>& table) noexcept {
  // KissFFT only reads a setup during an out-of-place transform; its API is not const.
  return reinterpret_cast<kiss_fft_cfg>(const_cast<float*>(table.data()));
}

struct Complex {
  float re, im;
};

Complex twiddle_at(const SharedTable<float>& pairs, int k) noexcept {
  const std::size_t i = static_cast<std::size_t>(2 * (k - 1));
  return {pairs[i], pairs[i + 1]};
}

Complex times(Complex a, Complex b) noexcept { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }

}  // namespace

RealFft::RealFft(int n) : n_(n) {
  if (n < 2 || n % 2 != 0 || n > kMaxSize)
    throw std::invalid_argument("RealFft: size " + std::to_string(n) + " is not even in 2 .. " +
                                std::to_string(kMaxSize));
  const int m = n / 2;
  forward_ = complex_setup(m, false);
  inverse_ = complex_setup(m, true);
  split_forward_ = split_twiddles(m, false);
  split_inverse_ = split_twiddles(m, true);
}

void RealFft::share_tables(TableInterner& tables) {
  forward_ = tables.intern(forward_);
  inverse_ = tables.intern(inverse_);
  split_forward_ = tables.intern(split_forward_);
  split_inverse_ = tables.intern(split_inverse_);
}

// Packs the n real samples as m = n/2 complex ones (even samples real, odd imaginary), takes
// their m-point DFT Z, and separates the real signal's spectrum X from it:
//   X_k     = (Z_k + conj Z_{m-k}) / 2 + w_k (Z_k - conj Z_{m-k}) / 2,
//   X_{m-k} = conj of the same with the signs of the w_k term swapped,
// in kiss_fftr's steps. Where k = m - k (k = m/2) its second assignment is the one that stays,
// so that is the one used here.
void RealFft::power_spectrum(std::span<const float> x, std::span<float> power, int first, int last) const noexcept {
  const int m = n_ / 2;
  if (last < 0 || last > m) last = m;
  if (first < 0) first = 0;
  alignas(32) float scratch[kMaxSize];
  auto* z = reinterpret_cast<kiss_fft_cpx*>(scratch);
  kiss_fft(setup_of(forward_), reinterpret_cast<const kiss_fft_cpx*>(x.data()), z);
  const auto put = [&](int k, float re, float im) {
    if (k >= first && k <= last) power[static_cast<std::size_t>(k)] = re * re + im * im;
  };
  put(0, z[0].r + z[0].i, 0.0f);
  put(m, z[0].r - z[0].i, 0.0f);
  for (int k = 1; k <= m / 2; ++k) {
    const Complex zk{z[k].r, z[k].i}, znk{z[m - k].r, -z[m - k].i};
    const Complex sum{zk.re + znk.re, zk.im + znk.im}, difference{zk.re - znk.re, zk.im - znk.im};
    const Complex w = times(difference, twiddle_at(split_forward_, k));
    if (k != m - k) put(k, (sum.re + w.re) * 0.5f, (sum.im + w.im) * 0.5f);
    put(m - k, (sum.re - w.re) * 0.5f, (w.im - sum.im) * 0.5f);
  }
}

// The split run backwards: rebuilds the m-point complex spectrum whose inverse DFT is the
// real signal packed as above (kiss_fftri's steps), from the real spectrum p (imaginary 0).
void RealFft::inverse_real_even(std::span<const float> p, std::span<float> y) const noexcept {
  const int m = n_ / 2;
  alignas(32) float scratch[kMaxSize];
  auto* z = reinterpret_cast<kiss_fft_cpx*>(scratch);
  z[0].r = p[0] + p[static_cast<std::size_t>(m)];
  z[0].i = p[0] - p[static_cast<std::size_t>(m)];
  for (int k = 1; k <= m / 2; ++k) {
    const Complex xk{p[static_cast<std::size_t>(k)], 0.0f};
    const Complex xnk{p[static_cast<std::size_t>(m - k)], -0.0f};  // conj of (p, 0), as kiss_fftri negates
    const Complex even{xk.re + xnk.re, xk.im + xnk.im};
    const Complex odd = times(Complex{xk.re - xnk.re, xk.im - xnk.im}, twiddle_at(split_inverse_, k));
    z[k].r = even.re + odd.re;
    z[k].i = even.im + odd.im;
    z[m - k].r = even.re - odd.re;
    z[m - k].i = -(even.im - odd.im);
  }
  kiss_fft(setup_of(inverse_), z, reinterpret_cast<kiss_fft_cpx*>(y.data()));
}

}  // namespace jali::analysis
