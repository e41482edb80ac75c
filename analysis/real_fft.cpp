#include "real_fft.h"

#include "lanes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace jali::analysis {

namespace {

inline Lanes load4(const float* p) noexcept { return load_lanes(p); }
inline void store4(float* p, Lanes v) noexcept { store_lanes(p, v); }
#define JALI_SHUFFLE JALI_SHUFFLE_LANES

inline Lanes reversed(Lanes a) noexcept { return JALI_SHUFFLE(a, a, 3, 2, 1, 0); }

// Rows a, b, c, d become columns.
inline void transpose(Lanes& a, Lanes& b, Lanes& c, Lanes& d) noexcept {
  const Lanes t0 = JALI_SHUFFLE(a, b, 0, 4, 1, 5), t1 = JALI_SHUFFLE(a, b, 2, 6, 3, 7);
  const Lanes t2 = JALI_SHUFFLE(c, d, 0, 4, 1, 5), t3 = JALI_SHUFFLE(c, d, 2, 6, 3, 7);
  a = JALI_SHUFFLE(t0, t2, 0, 1, 4, 5);
  b = JALI_SHUFFLE(t0, t2, 2, 3, 6, 7);
  c = JALI_SHUFFLE(t1, t3, 0, 1, 4, 5);
  d = JALI_SHUFFLE(t1, t3, 2, 3, 6, 7);
}

// (r, i) *= (wr, wi)
template <typename T, typename W>
[[gnu::always_inline]] inline void rotate(T& r, T& i, W wr, W wi) noexcept {
  const T t = r * wr - i * wi;
  i = r * wi + i * wr;
  r = t;
}

// The radix-R DFT of a (in place), R = 2, 3 or 4: b_k = sum_j a_j exp(-2 pi i j k / R).
template <int R, typename T>
[[gnu::always_inline]] inline void butterfly(T (&ar)[R], T (&ai)[R]) noexcept {
  if constexpr (R == 2) {
    const T r1 = ar[0] - ar[1], i1 = ai[0] - ai[1];
    ar[0] += ar[1]; ai[0] += ai[1];
    ar[1] = r1; ai[1] = i1;
  } else if constexpr (R == 3) {
    constexpr float c3 = 0.86602540378443864676f;  // sin(2 pi / 3)
    const T tr = ar[1] + ar[2], ti = ai[1] + ai[2];
    const T dr = ar[1] - ar[2], di = ai[1] - ai[2];
    const T mr = ar[0] - 0.5f * tr, mi = ai[0] - 0.5f * ti;
    ar[0] += tr; ai[0] += ti;
    ar[1] = mr + c3 * di; ai[1] = mi - c3 * dr;
    ar[2] = mr - c3 * di; ai[2] = mi + c3 * dr;
  } else {
    const T t0r = ar[0] + ar[2], t0i = ai[0] + ai[2];
    const T t1r = ar[0] - ar[2], t1i = ai[0] - ai[2];
    const T t2r = ar[1] + ar[3], t2i = ai[1] + ai[3];
    const T t3r = ar[1] - ar[3], t3i = ai[1] - ai[3];
    ar[0] = t0r + t2r; ai[0] = t0i + t2i;
    ar[2] = t0r - t2r; ai[2] = t0i - t2i;
    ar[1] = t1r + t3i; ai[1] = t1i - t3r;  // t1 - i t3
    ar[3] = t1r - t3i; ai[3] = t1i + t3r;  // t1 + i t3
  }
}

// One Stockham decimation-in-frequency stage of radix R: for each of the s interleaved
// sequences (index q) of length R m,
//   y[q + s (R p + k)] = w^(p k) * sum_j x[q + s (p + j m)] exp(-2 pi i j k / R),
// with w = exp(-2 pi i / (R m)); twiddles at tw[p (R - 1) + k - 1].
// s a multiple of 4: four sequences at a time.
// Eight floats as one value: one AVX register in the AVX2 copy of complex_forward(), two
// SSE registers otherwise. Every lane does the same operations as with Lanes or float, so
// the results do not depend on the width.
using Eight = float __attribute__((vector_size(32)));

template <typename V>
[[gnu::always_inline]] inline void load_v(V& v, const float* p) noexcept {
  std::memcpy(&v, p, sizeof v);
}
template <typename V>
[[gnu::always_inline]] inline void store_v(float* p, const V& v) noexcept {
  std::memcpy(p, &v, sizeof v);
}

// One Stockham decimation-in-frequency stage of radix R: for each of the s interleaved
// sequences (index q) of length R m,
//   y[q + s (R p + k)] = w^(p k) * sum_j x[q + s (p + j m)] exp(-2 pi i j k / R),
// with w = exp(-2 pi i / (R m)); twiddles at tw[p (R - 1) + k - 1].
// s a multiple of the width of V: that many sequences at a time.
template <int R, typename V>
[[gnu::always_inline]] inline void stage_lanes(const float* __restrict xr, const float* __restrict xi,
                                               float* __restrict yr, float* __restrict yi, int m, int s,
                                               const float* twr, const float* twi) noexcept {
  constexpr int width = sizeof(V) / sizeof(float);
  for (int p = 0; p < m; ++p) {
    float wr[R], wi[R];
    #pragma GCC unroll 4
    for (int k = 1; k < R; ++k) {
      wr[k] = twr[p * (R - 1) + k - 1];
      wi[k] = twi[p * (R - 1) + k - 1];
    }
    for (int q = 0; q < s; q += width) {
      V ar[R], ai[R];
      #pragma GCC unroll 4
      for (int j = 0; j < R; ++j) {
        load_v(ar[j], xr + q + s * (p + j * m));
        load_v(ai[j], xi + q + s * (p + j * m));
      }
      butterfly<R>(ar, ai);
      #pragma GCC unroll 4
      for (int k = 1; k < R; ++k) rotate(ar[k], ai[k], wr[k], wi[k]);
      #pragma GCC unroll 4
      for (int k = 0; k < R; ++k) {
        store_v(yr + q + s * (R * p + k), ar[k]);
        store_v(yi + q + s * (R * p + k), ai[k]);
      }
    }
  }
}

// The same stage one value at a time (any s).
template <int R>
[[gnu::always_inline]] inline void stage_scalar(const float* __restrict xr, const float* __restrict xi, float* __restrict yr,
                  float* __restrict yi, int m, int s, const float* twr, const float* twi) noexcept {
  for (int p = 0; p < m; ++p)
    for (int q = 0; q < s; ++q) {
      float ar[R], ai[R];
      #pragma GCC unroll 4
      for (int j = 0; j < R; ++j) {
        ar[j] = xr[q + s * (p + j * m)];
        ai[j] = xi[q + s * (p + j * m)];
      }
      butterfly<R>(ar, ai);
      #pragma GCC unroll 4
      for (int k = 1; k < R; ++k) rotate(ar[k], ai[k], twr[p * (R - 1) + k - 1], twi[p * (R - 1) + k - 1]);
      #pragma GCC unroll 4
      for (int k = 0; k < R; ++k) {
        yr[q + s * (R * p + k)] = ar[k];
        yi[q + s * (R * p + k)] = ai[k];
      }
    }
}

// The first radix-4 stage (s = 1, m a multiple of 4): four butterflies p at a time, their
// outputs y[4 p + k] transposed into place. Twiddles at tw[(k - 1) m + p].
[[gnu::always_inline]] inline void first_stage4(const float* __restrict xr, const float* __restrict xi, float* __restrict yr,
                  float* __restrict yi, int m, const float* twr, const float* twi) noexcept {
  for (int p = 0; p < m; p += kLanes) {
    Lanes ar[4], ai[4];
    #pragma GCC unroll 4
    for (int j = 0; j < 4; ++j) {
      ar[j] = load4(xr + p + j * m);
      ai[j] = load4(xi + p + j * m);
    }
    butterfly<4>(ar, ai);
    #pragma GCC unroll 4
    for (int k = 1; k < 4; ++k) rotate(ar[k], ai[k], load4(twr + (k - 1) * m + p), load4(twi + (k - 1) * m + p));
    transpose(ar[0], ar[1], ar[2], ar[3]);
    transpose(ai[0], ai[1], ai[2], ai[3]);
    #pragma GCC unroll 4
    for (int j = 0; j < 4; ++j) {
      store4(yr + 4 * p + 4 * j, ar[j]);
      store4(yi + 4 * p + 4 * j, ai[j]);
    }
  }
}

template <int R>
[[gnu::always_inline]] inline void run_stage(const float* xr, const float* xi, float* yr, float* yi, int m, int s,
                                             const float* twr, const float* twi) noexcept {
  if (s % 8 == 0)
    stage_lanes<R, Eight>(xr, xi, yr, yi, m, s, twr, twi);
  else if (s % kLanes == 0)
    stage_lanes<R, Lanes>(xr, xi, yr, yi, m, s, twr, twi);
  else
    stage_scalar<R>(xr, xi, yr, yi, m, s, twr, twi);
}

}  // namespace

RealFft::RealFft(int n) : n_(n), half_(n / 2) {
  if (n < 2 || n % 2 != 0) throw std::invalid_argument("RealFft: size must be even, got " + std::to_string(n));
  // Radices: 4s first (their later stages have s a multiple of 4), then a 2, then 3s.
  std::vector<int> radices;
  int rest = half_;
  while (rest % 4 == 0) { radices.push_back(4); rest /= 4; }
  if (rest % 2 == 0) { radices.push_back(2); rest /= 2; }
  while (rest % 3 == 0) { radices.push_back(3); rest /= 3; }
  if (rest != 1)
    throw std::invalid_argument("RealFft: size/2 must be a product of 2s and 3s, got " + std::to_string(n));

  int length = half_, s = 1;
  for (const int r : radices) {
    Stage st;
    st.radix = r;
    st.m = length / r;
    st.s = s;
    st.twiddles = tw_re_.size();
    st.first4 = s == 1 && r == 4 && st.m % kLanes == 0;
    tw_re_.resize(st.twiddles + static_cast<std::size_t>((r - 1) * st.m));
    tw_im_.resize(tw_re_.size());
    for (int p = 0; p < st.m; ++p)
      for (int k = 1; k < r; ++k) {
        const double angle = -2.0 * std::numbers::pi * p * k / length;
        const std::size_t at = st.twiddles + static_cast<std::size_t>(st.first4 ? (k - 1) * st.m + p : p * (r - 1) + k - 1);
        tw_re_[at] = static_cast<float>(std::cos(angle));
        tw_im_[at] = static_cast<float>(std::sin(angle));
      }
    stages_.push_back(st);
    length = st.m;
    s *= r;
  }
  rot_re_.resize(static_cast<std::size_t>(half_ + 1));
  rot_im_.resize(static_cast<std::size_t>(half_ + 1));
  for (int k = 0; k <= half_; ++k) {
    const double angle = -2.0 * std::numbers::pi * k / n_;
    rot_re_[static_cast<std::size_t>(k)] = static_cast<float>(std::cos(angle));
    rot_im_[static_cast<std::size_t>(k)] = static_cast<float>(std::sin(angle));
  }
  for (auto* v : {&a_re_, &a_im_, &b_re_, &b_im_}) v->assign(static_cast<std::size_t>(half_), 0.0f);
}

JALI_WIDE_VECTOR_CLONES void RealFft::complex_forward(float* re, float* im, const float** out_re, const float** out_im) noexcept {
  // Ping-pong between (re, im) and the other work buffer.
  float* xr = re;
  float* xi = im;
  float* yr = re == a_re_.data() ? b_re_.data() : a_re_.data();
  float* yi = re == a_re_.data() ? b_im_.data() : a_im_.data();
  for (const Stage& st : stages_) {
    const float* twr = tw_re_.data() + st.twiddles;
    const float* twi = tw_im_.data() + st.twiddles;
    if (st.first4)
      first_stage4(xr, xi, yr, yi, st.m, twr, twi);
    else if (st.radix == 4)
      run_stage<4>(xr, xi, yr, yi, st.m, st.s, twr, twi);
    else if (st.radix == 2)
      run_stage<2>(xr, xi, yr, yi, st.m, st.s, twr, twi);
    else
      run_stage<3>(xr, xi, yr, yi, st.m, st.s, twr, twi);
    std::swap(xr, yr);
    std::swap(xi, yi);
  }
  *out_re = xr;
  *out_im = xi;
}

void RealFft::power_spectrum(std::span<const float> x, std::span<float> power, int first, int last) noexcept {
  const int M = half_;
  if (last < 0 || last > M) last = M;
  if (first < 0) first = 0;
  // z_j = x_2j + i x_2j+1 (M is a multiple of 4 for every size the analysis uses).
  float* ar = a_re_.data();
  float* ai = a_im_.data();
  int j = 0;
  for (; j + kLanes <= M; j += kLanes) {
    const Lanes lo = load4(x.data() + 2 * j), hi = load4(x.data() + 2 * j + kLanes);
    store4(ar + j, JALI_SHUFFLE(lo, hi, 0, 2, 4, 6));
    store4(ai + j, JALI_SHUFFLE(lo, hi, 1, 3, 5, 7));
  }
  for (; j < M; ++j) {
    ar[j] = x[static_cast<std::size_t>(2 * j)];
    ai[j] = x[static_cast<std::size_t>(2 * j + 1)];
  }
  const float* zr = nullptr;
  const float* zi = nullptr;
  complex_forward(ar, ai, &zr, &zi);
  // X_k = E_k + w^k O_k with E_k = (Z_k + conj Z_(M-k)) / 2, O_k = (Z_k - conj Z_(M-k)) / 2i,
  // w = exp(-2 pi i / n); Z_M = Z_0.
  auto scalar_bin = [&](int k) {
    const int k1 = k == M ? 0 : k;
    const int k2 = k == 0 ? 0 : M - k;
    const float er = 0.5f * (zr[k1] + zr[k2]), ei = 0.5f * (zi[k1] - zi[k2]);
    const float orr = 0.5f * (zi[k1] + zi[k2]), oi = -0.5f * (zr[k1] - zr[k2]);
    const float wr = rot_re_[static_cast<std::size_t>(k)], wi = rot_im_[static_cast<std::size_t>(k)];
    const float xr = er + (orr * wr - oi * wi);
    const float xi = ei + (orr * wi + oi * wr);
    power[static_cast<std::size_t>(k)] = xr * xr + xi * xi;
  };
  int k = first;
  if (k == 0) scalar_bin(k++);
  // Bins 1 .. M-1 four at a time; Z_(M-k) read backwards.
  for (; k + kLanes - 1 <= std::min(last, M - 1); k += kLanes) {
    const Lanes z1r = load4(zr + k), z1i = load4(zi + k);
    const Lanes z2r = reversed(load4(zr + M - k - 3)), z2i = reversed(load4(zi + M - k - 3));
    const Lanes er = 0.5f * (z1r + z2r), ei = 0.5f * (z1i - z2i);
    const Lanes orr = 0.5f * (z1i + z2i), oi = -0.5f * (z1r - z2r);
    const Lanes wr = load4(rot_re_.data() + k), wi = load4(rot_im_.data() + k);
    const Lanes xr = er + (orr * wr - oi * wi);
    const Lanes xi = ei + (orr * wi + oi * wr);
    store4(power.data() + k, xr * xr + xi * xi);
  }
  for (; k <= last; ++k) scalar_bin(k);
}

void RealFft::inverse_real_even(std::span<const float> p, std::span<float> y) noexcept {
  const int M = half_;
  // Z_k = (P_k + P_(M-k)) + i exp(+2 pi i k / n) (P_k - P_(M-k)) is, up to the scale
  // (none is applied), the DFT of z_j = y_2j + i y_2j+1. It is stored with real and
  // imaginary parts swapped: swap(FFT(swap(Z))) is the inverse DFT.
  float* ar = a_re_.data();
  float* ai = a_im_.data();
  auto scalar_bin = [&](int k) {
    const float pk = p[static_cast<std::size_t>(k)], pm = p[static_cast<std::size_t>(M - k)];
    const float d = pk - pm;
    ai[k] = (pk + pm) + rot_im_[static_cast<std::size_t>(k)] * d;
    ar[k] = rot_re_[static_cast<std::size_t>(k)] * d;
  };
  scalar_bin(0);
  int k = 1;
  for (; k + kLanes - 1 <= M - 1; k += kLanes) {
    const Lanes pk = load4(p.data() + k), pm = reversed(load4(p.data() + M - k - 3));
    const Lanes d = pk - pm;
    store4(ai + k, (pk + pm) + load4(rot_im_.data() + k) * d);
    store4(ar + k, load4(rot_re_.data() + k) * d);
  }
  for (; k < M; ++k) scalar_bin(k);
  const float* outr = nullptr;
  const float* outi = nullptr;
  complex_forward(ar, ai, &outr, &outi);
  int j = 0;
  for (; j + kLanes <= M; j += kLanes) {
    const Lanes re = load4(outi + j), im = load4(outr + j);
    store4(y.data() + 2 * j, JALI_SHUFFLE(re, im, 0, 4, 1, 5));
    store4(y.data() + 2 * j + kLanes, JALI_SHUFFLE(re, im, 2, 6, 3, 7));
  }
  for (; j < M; ++j) {
    y[static_cast<std::size_t>(2 * j)] = outi[j];
    y[static_cast<std::size_t>(2 * j + 1)] = outr[j];
  }
}

}  // namespace jali::analysis
