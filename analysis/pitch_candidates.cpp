#include "pitch_candidates.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "lanes.h"
#include "peak_interpolation.h"

namespace jali::analysis {

namespace {

using Doubles = double __attribute__((vector_size(32)));
using Floats = float __attribute__((vector_size(16)));

[[gnu::always_inline]] inline void load_doubles(Doubles& d, const float* p) noexcept {
  Floats f;
  std::memcpy(&f, p, sizeof f);
  d = __builtin_convertvector(f, Doubles);
}

// The local mean of x over [mean_lo, mean_hi) (one longest period each side of the
// centre), the mean-removed frame x[first ..] times the window (n samples) into frame,
// and over [p0, p1] of the frame the peak of |windowed| (Praat's local peak) and of
// |unwindowed| (for the running global peak). Four values at a time, each value computed
// as one at a time would (the mean's four partial sums are exact for 16-bit audio and
// differ in the last bit at most otherwise).
JALI_WIDE_VECTOR_CLONES void prepare_frame(const float* x, int mean_lo, int mean_hi, int first, const float* window,
                                           int n, int p0, int p1, float* frame, double& mean_out,
                                           double& local_peak_out, double& raw_peak_out) noexcept {
  Doubles sum = {};
  int i = mean_lo;
  for (; i + 4 <= mean_hi; i += 4) {
    Doubles v;
    load_doubles(v, x + i);
    sum += v;
  }
  double mean = (sum[0] + sum[1]) + (sum[2] + sum[3]);
  for (; i < mean_hi; ++i) mean += x[i];
  mean /= static_cast<double>(mean_hi - mean_lo);

  const float* xs = x + first;
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    Doubles v, w;
    load_doubles(v, xs + j);
    load_doubles(w, window + j);
    const Floats f = __builtin_convertvector((v - mean) * w, Floats);
    std::memcpy(frame + j, &f, sizeof f);
  }
  for (; j < n; ++j) frame[j] = static_cast<float>((xs[j] - mean) * window[j]);

  // The peaks four at a time: a maximum is exact and the values are finite and >= +0
  // (sign bits cleared), so the order of the comparisons does not change it.
  using Bits = long long __attribute__((vector_size(32)));
  const Bits magnitude_bits = {~(1LL << 63), ~(1LL << 63), ~(1LL << 63), ~(1LL << 63)};
  const auto clear_sign = [&](Doubles& v) {  // by reference: see load_doubles
    Bits b;
    std::memcpy(&b, &v, sizeof b);
    b &= magnitude_bits;
    std::memcpy(&v, &b, sizeof v);
  };
  Doubles local4 = {}, raw4 = {};
  for (j = p0; j + 4 <= p1 + 1; j += 4) {
    Doubles f, v;
    load_doubles(f, frame + j);
    load_doubles(v, xs + j);
    v -= mean;
    clear_sign(f);
    clear_sign(v);
    local4 = local4 < f ? f : local4;
    raw4 = raw4 < v ? v : raw4;
  }
  double local_peak = std::max(std::max(local4[0], local4[1]), std::max(local4[2], local4[3]));
  double raw_peak = std::max(std::max(raw4[0], raw4[1]), std::max(raw4[2], raw4[3]));
  for (; j <= p1; ++j) {
    local_peak = std::max(local_peak, static_cast<double>(std::fabs(frame[j])));
    raw_peak = std::max(raw_peak, std::fabs(xs[j] - mean));
  }
  mean_out = mean;
  local_peak_out = local_peak;
  raw_peak_out = raw_peak;
}

// r[B + i] = r[B - i] = ac[i] / ac0 / window_r[i] (as ac[i] * inverse_ac0 * inverse_window_r[i])
// for i in 1..B, r[B] = 1: four lags at a time, each by the same two products.
JALI_WIDE_VECTOR_CLONES void normalise_lags(const float* ac, double inverse_ac0, const double* inverse_window_r, int B,
                                            double* r) noexcept {
  r[B] = 1.0;
  int i = 1;
  for (; i + 4 <= B + 1; i += 4) {
    Doubles a, w;
    load_doubles(a, ac + i);
    std::memcpy(&w, inverse_window_r + i, sizeof w);
    const Doubles v = a * inverse_ac0 * w;
    std::memcpy(r + B + i, &v, sizeof v);
    r[B - i] = v[0];
    r[B - i - 1] = v[1];
    r[B - i - 2] = v[2];
    r[B - i - 3] = v[3];
  }
  for (; i <= B; ++i) {
    const double v = ac[i] * inverse_ac0 * inverse_window_r[i];
    r[B + i] = v;
    r[B - i] = v;
  }
}

}  // namespace

PitchCandidateAnalyzer::PitchCandidateAnalyzer(double rate_hz, double floor_hz, double ceiling_hz,
                                               int max_candidates, double voicing_threshold,
                                               double octave_cost)
    : rate_(rate_hz),
      dx_(1.0 / rate_hz),
      floor_(floor_hz),
      ceiling_(std::min(ceiling_hz, 0.5 * rate_hz)),
      voicing_threshold_(voicing_threshold),
      octave_cost_(octave_cost) {
  // Sound_to_Pitch_any: maxnCandidates is raised to ceiling/floor if lower.
  max_candidates_ = std::max(max_candidates, static_cast<int>(std::floor(ceiling_ / floor_)));
  max_candidates_ = std::clamp(max_candidates_, 2, kMaxPitchCandidates);
  // Longest period, for the local mean (one period each side) and peak (half a period).
  nsamp_period_ = static_cast<int>(std::floor(rate_ / floor_));
  halfnsamp_period_ = nsamp_period_ / 2 + 1;
  // Window: 3 periods of the floor (periodsPerWindow = 3), an even number of samples.
  const double dt_window = 3.0 / floor_;
  nsamp_window_ = static_cast<int>(std::floor(dt_window * rate_));
  halfnsamp_window_ = nsamp_window_ / 2 - 1;
  nsamp_window_ = 2 * halfnsamp_window_;
  maximum_lag_ = std::min(static_cast<int>(std::floor(nsamp_window_ / 3.0)) + 2, nsamp_window_);
  // AC_HANNING: interpolation depth 0.5 window; FFT long enough that no circular
  // wrap reaches the lags used.
  brent_ixmax_ = static_cast<int>(std::floor(nsamp_window_ * 0.5));
  // Praat takes the power of two >= 1.5 windows; 3 x a power of two works as well (only
  // lags <= brent_ixmax are used, far from the circular wrap) and is 20 % cheaper when it
  // is the smaller (e.g. 384 instead of 512 at 6 kHz).
  int pow2 = 1;
  while (pow2 < nsamp_window_ * 1.5) pow2 *= 2;
  int three = 3;
  while (three < nsamp_window_ * 1.5) three *= 2;
  nfft_ = std::min(pow2, three);
  extent_ = std::max(nsamp_period_, halfnsamp_window_);

  std::vector<float> window(static_cast<std::size_t>(nsamp_window_));
  std::vector<double> w(static_cast<std::size_t>(nsamp_window_));
  for (int i = 1; i <= nsamp_window_; ++i) {
    w[static_cast<std::size_t>(i - 1)] = 0.5 - 0.5 * std::cos(i * 2.0 * std::numbers::pi / (nsamp_window_ + 1));
    window[static_cast<std::size_t>(i - 1)] = static_cast<float>(w[static_cast<std::size_t>(i - 1)]);
  }
  window_ = SharedTable<float>(std::move(window));
  // Normalised autocorrelation of the window (computed directly, in double).
  std::vector<double> window_r(static_cast<std::size_t>(nsamp_window_ + 1), 0.0);
  for (int lag = 0; lag <= nsamp_window_; ++lag) {
    double s = 0.0;
    for (int i = 0; i + lag < nsamp_window_; ++i)
      s += w[static_cast<std::size_t>(i)] * w[static_cast<std::size_t>(i + lag)];
    window_r[static_cast<std::size_t>(lag)] = s;
  }
  const double r0 = window_r[0];
  for (double& v : window_r) v /= r0;
  std::vector<double> inverse(window_r.size());
  for (std::size_t i = 0; i < window_r.size(); ++i) inverse[i] = window_r[i] > 0.0 ? 1.0 / window_r[i] : 0.0;
  inverse_window_r_ = SharedTable<double>(std::move(inverse));

  r_.assign(static_cast<std::size_t>(2 * brent_ixmax_ + 1), 0.0);
  fft_ = RealFft(nfft_);
}

void PitchCandidateAnalyzer::share_tables(TableInterner& tables) {
  window_ = tables.intern(window_);
  inverse_window_r_ = tables.intern(inverse_window_r_);
  fft_.share_tables(tables);
}

std::int64_t PitchCandidateAnalyzer::first_sample(double t) const noexcept {
  // Praat: leftSample = Sampled_xToLowIndex(t) with sample i (1-based) at (i - 0.5) dx.
  const auto left0 = static_cast<std::int64_t>(std::floor(t * rate_ - 0.5));
  return left0 + 1 - extent_;
}

void PitchCandidateAnalyzer::analyse(std::span<const float> x, PitchCandidates& out, bool refine_all,
                                     std::span<double> r_out) noexcept {
  const int E = extent_;
  const int first = E - halfnsamp_window_;
  const int p0 = std::max(0, halfnsamp_window_ - halfnsamp_period_);
  const int p1 = std::min(nsamp_window_ - 1, halfnsamp_window_ + halfnsamp_period_ - 1);
  double mean = 0.0, local_peak = 0.0, raw_peak = 0.0;
  // Scratch on the stack, which stays in the cache from one stream to the next (nfft_ is at
  // most RealFft::kMaxSize).
  alignas(32) float frame[RealFft::kMaxSize];
  alignas(32) float power[RealFft::kMaxSize / 2 + 1];
  const std::span<float> frame_span(frame, static_cast<std::size_t>(nfft_));
  prepare_frame(x.data(), E - nsamp_period_, E + nsamp_period_, first, window_.data(), nsamp_window_, p0, p1,
                frame, mean, local_peak, raw_peak);
  std::fill(frame + nsamp_window_, frame + nfft_, 0.0f);
  out.local_peak = local_peak;
  out.raw_peak = raw_peak;
  out.count = 1;
  out.refined = refine_all;
  out.frequency[0] = 0.0;
  out.strength[0] = 0.0;
  if (local_peak == 0.0) return;  // absolute silence is always voiceless

  // Autocorrelation = inverse FFT of the power spectrum.
  const std::span<float> power_span(power, static_cast<std::size_t>(nfft_ / 2 + 1));
  fft_.power_spectrum(frame_span, power_span);
  fft_.inverse_real_even(power_span, frame_span);
  const double ac0 = frame[0];
  if (!(ac0 > 0.0)) return;
  const int B = brent_ixmax_;
  const double inverse_ac0 = 1.0 / ac0;
  normalise_lags(frame, inverse_ac0, inverse_window_r_.data(), B, r_out.data());
  auto r = [&](int lag) { return r_out[static_cast<std::size_t>(B + lag)]; };
  const std::span<const double> rs(r_out);

  // Candidates: maxima of r above half the voicing threshold; when full, a new maximum
  // replaces the weakest (with a bonus for high frequencies, the octave cost).
  for (int i = 2; i < maximum_lag_ && i < B; ++i) {
    if (!(r(i) > 0.5 * voicing_threshold_ && r(i) > r(i - 1) && r(i) >= r(i + 1))) continue;
    const double dr = 0.5 * (r(i + 1) - r(i - 1)), d2r = 2.0 * r(i) - r(i - 1) - r(i + 1);
    const double frequency = 1.0 / dx_ / (i + dr / d2r);
    // 1-based position in rs of lag L is L + B + 1.
    double strength = interpolate_sinc(rs, 1.0 / dx_ / frequency + B + 1, 30);
    if (strength > 1.0) strength = 1.0 / strength;  // high values from short windows
    int place = -1;
    if (out.count < max_candidates_) {
      place = out.count++;
    } else {
      double weakest = 2.0;
      for (int k = 1; k < max_candidates_; ++k) {
        const double local = out.strength[static_cast<std::size_t>(k)] -
                             octave_cost_ * std::log2(floor_ / out.frequency[static_cast<std::size_t>(k)]);
        if (local < weakest) {
          weakest = local;
          place = k;
        }
      }
      if (strength - octave_cost_ * std::log2(floor_ / frequency) <= weakest) place = -1;
    }
    if (place >= 0) {
      out.frequency[static_cast<std::size_t>(place)] = frequency;
      out.strength[static_cast<std::size_t>(place)] = strength;
      out.lag[static_cast<std::size_t>(place)] = i;
    }
  }
  if (refine_all)
    for (int k = 1; k < out.count; ++k) refine(rs, out, k);
}

void PitchCandidateAnalyzer::refine(std::span<const double> r, PitchCandidates& c, int k) const noexcept {
  // Second pass: maximise the sinc interpolation (depth 70, or 700 above 0.3 fs).
  if (k <= 0 || k >= c.count) return;
  const auto i = static_cast<std::size_t>(k);
  const int B = brent_ixmax_;
  const int depth = c.frequency[i] > 0.3 / dx_ ? 700 : 70;
  const RefinedPeak p = improve_maximum(r, c.lag[i] + B + 1, depth);
  c.frequency[i] = 1.0 / dx_ / (p.position - (B + 1));
  c.strength[i] = p.value > 1.0 ? 1.0 / p.value : p.value;
}

}  // namespace jali::analysis
