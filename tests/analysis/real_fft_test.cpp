// RealFft against a direct DFT in double precision, at every size the analysis uses
// (pitch: 384, 512, 768; high band: 256, 512) and a few more factorisations.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/real_fft.h"

namespace {

std::vector<double> direct_power(const std::vector<float>& x) {
  const std::size_t n = x.size();
  std::vector<double> p(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    double re = 0.0, im = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
      const double a = -2.0 * std::numbers::pi * static_cast<double>(k * t % n) / static_cast<double>(n);
      re += x[t] * std::cos(a);
      im += x[t] * std::sin(a);
    }
    p[k] = re * re + im * im;
  }
  return p;
}

}  // namespace

TEST_CASE("RealFft power spectrum and inverse match a direct DFT", "[analysis][fft]") {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise;
  for (const int n : {8, 12, 24, 96, 256, 384, 512, 768}) {
    std::vector<float> x(static_cast<std::size_t>(n));
    for (float& v : x) v = noise(rng);
    jali::analysis::RealFft fft(n);
    std::vector<float> power(static_cast<std::size_t>(n / 2 + 1));
    fft.power_spectrum(x, power);
    const auto want = direct_power(x);
    double peak = 0.0, err = 0.0;
    for (std::size_t k = 0; k < want.size(); ++k) {
      peak = std::max(peak, want[k]);
      err = std::max(err, std::fabs(power[k] - want[k]));
    }
    // Inverse of the power spectrum = n x circular autocorrelation.
    std::vector<float> r(static_cast<std::size_t>(n));
    fft.inverse_real_even(power, r);
    double r_err = 0.0;
    const double r0 = n * [&] {
      double s = 0.0;
      for (float v : x) s += static_cast<double>(v) * v;
      return s;
    }();
    for (int lag = 0; lag < n; ++lag) {
      double s = 0.0;
      for (int t = 0; t < n; ++t) s += static_cast<double>(x[static_cast<std::size_t>(t)]) * x[static_cast<std::size_t>((t + lag) % n)];
      r_err = std::max(r_err, std::fabs(r[static_cast<std::size_t>(lag)] - n * s));
    }
    std::printf("RealFft n=%3d: max power error %.1e of peak, max autocorrelation error %.1e of r0\n", n,
                err / peak, r_err / r0);
    CHECK(err / peak < 1e-5);
    CHECK(r_err / r0 < 1e-5);
  }
}

TEST_CASE("RealFft power spectrum of a bin range writes only that range", "[analysis][fft]") {
  const int n = 512;
  std::vector<float> x(n);
  for (int t = 0; t < n; ++t) x[static_cast<std::size_t>(t)] = static_cast<float>(std::sin(0.3 * t) + 0.1 * t / n);
  jali::analysis::RealFft fft(n);
  std::vector<float> all(n / 2 + 1), part(n / 2 + 1, -1.0f);
  fft.power_spectrum(x, all);
  fft.power_spectrum(x, part, 85, 214);
  for (int k = 0; k <= n / 2; ++k) {
    if (k < 85 || k > 214)
      CHECK(part[static_cast<std::size_t>(k)] == -1.0f);
    else
      CHECK(part[static_cast<std::size_t>(k)] == Approx(all[static_cast<std::size_t>(k)]).epsilon(1e-6).margin(1e-6));
  }
}

TEST_CASE("RealFft rejects odd and empty sizes", "[analysis][fft]") {
  CHECK_THROWS_AS(jali::analysis::RealFft(7), std::invalid_argument);
  CHECK_THROWS_AS(jali::analysis::RealFft(0), std::invalid_argument);
  CHECK_THROWS_AS(jali::analysis::RealFft(-4), std::invalid_argument);
  CHECK(jali::analysis::RealFft(20).size() == 20);  // KissFFT factors 5 too
}
