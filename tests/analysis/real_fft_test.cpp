// RealFft against a direct DFT in double precision, at every size the analysis uses
// (pitch: 384, 512, 768; high band: 256, 512) and a few more factorisations.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/real_fft.h"

#include <kiss_fftr.h>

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

// Hands back the first table it was given with the same bytes (runtime/analysis_tables.h does
// the same for the process, behind a lock).
class FirstEqualTable final : public jali::analysis::TableInterner {
 public:
  jali::analysis::SharedTable<float> intern(const jali::analysis::SharedTable<float>& t) override {
    for (const auto& kept : floats_)
      if (kept.size() == t.size() && std::memcmp(kept.data(), t.data(), t.size() * sizeof(float)) == 0) return kept;
    floats_.push_back(t);
    return t;
  }
  jali::analysis::SharedTable<double> intern(const jali::analysis::SharedTable<double>& t) override { return t; }
  std::size_t kept() const { return floats_.size(); }

 private:
  std::vector<jali::analysis::SharedTable<float>> floats_;
};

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

// RealFft runs KissFFT's complex transform and does the real split itself, so that its setups
// can be shared. Its values agree with kiss_fftr's to float rounding (the library is built with
// -ffast-math, so its own rounding order is the compiler's), and sharing the setups changes no bit.
TEST_CASE("RealFft agrees with kiss_fftr and gives the same bits whether its setups are shared or not", "[analysis][fft]") {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise;
  for (const int n : {8, 12, 20, 24, 96, 256, 384, 512, 768, 1024, 2048, 4096}) {
    std::vector<float> x(static_cast<std::size_t>(n));
    for (float& v : x) v = noise(rng);
    const int m = n / 2;
    kiss_fftr_cfg forward = kiss_fftr_alloc(n, 0, nullptr, nullptr), inverse = kiss_fftr_alloc(n, 1, nullptr, nullptr);
    REQUIRE(forward != nullptr);
    REQUIRE(inverse != nullptr);
    std::vector<kiss_fft_cpx> bins(static_cast<std::size_t>(m + 1));
    kiss_fftr(forward, x.data(), bins.data());
    std::vector<float> kiss_power(static_cast<std::size_t>(m + 1));
    for (int k = 0; k <= m; ++k) {
      const kiss_fft_cpx b = bins[static_cast<std::size_t>(k)];
      kiss_power[static_cast<std::size_t>(k)] = b.r * b.r + b.i * b.i;
    }
    for (int k = 0; k <= m; ++k) bins[static_cast<std::size_t>(k)] = {kiss_power[static_cast<std::size_t>(k)], 0.0f};
    std::vector<float> kiss_r(static_cast<std::size_t>(n));
    kiss_fftri(inverse, bins.data(), kiss_r.data());
    kiss_fftr_free(forward);
    kiss_fftr_free(inverse);
    const float peak = *std::max_element(kiss_power.begin(), kiss_power.end());

    jali::analysis::RealFft own(n), shared(n), other(n);
    FirstEqualTable tables;
    shared.share_tables(tables);
    other.share_tables(tables);
    CHECK(tables.kept() == 4);  // two setups and two twiddle tables, the second RealFft's found equal
    std::vector<float> own_power(static_cast<std::size_t>(m + 1)), own_r(static_cast<std::size_t>(n));
    own.power_spectrum(x, own_power);
    own.inverse_real_even(own_power, own_r);
    INFO("n = " << n);
    for (int k = 0; k <= m; ++k)
      CHECK(std::fabs(own_power[static_cast<std::size_t>(k)] - kiss_power[static_cast<std::size_t>(k)]) <= 1e-6f * peak);
    for (int t = 0; t < n; ++t)
      CHECK(std::fabs(own_r[static_cast<std::size_t>(t)] - kiss_r[static_cast<std::size_t>(t)]) <= 1e-6f * kiss_r[0]);
    for (const jali::analysis::RealFft* fft : {&shared, &other}) {
      std::vector<float> power(static_cast<std::size_t>(m + 1), -1.0f), r(static_cast<std::size_t>(n), -1.0f);
      fft->power_spectrum(x, power);
      fft->inverse_real_even(own_power, r);
      CHECK(std::memcmp(power.data(), own_power.data(), power.size() * sizeof(float)) == 0);
      CHECK(std::memcmp(r.data(), own_r.data(), r.size() * sizeof(float)) == 0);
    }
  }
}

TEST_CASE("RealFft rejects odd and empty sizes", "[analysis][fft]") {
  CHECK_THROWS_AS(jali::analysis::RealFft(8192), std::invalid_argument);  // beyond its stack scratch
  CHECK_THROWS_AS(jali::analysis::RealFft(7), std::invalid_argument);
  CHECK_THROWS_AS(jali::analysis::RealFft(0), std::invalid_argument);
  CHECK_THROWS_AS(jali::analysis::RealFft(-4), std::invalid_argument);
  CHECK(jali::analysis::RealFft(20).size() == 20);  // KissFFT factors 5 too
}
