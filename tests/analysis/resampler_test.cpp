// StreamingResampler: the time contract (output j = input at j / out_rate), pass band and stop
// band, block-size independence, end of stream, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <utility>
#include <stdexcept>
#include <vector>

#include "analysis/resampler.h"

using jali::StreamingResampler;

namespace {

std::vector<float> sine(int rate, double hz, double seconds, double amplitude = 0.5) {
  std::vector<float> x(static_cast<std::size_t>(rate * seconds));
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>(amplitude * std::sin(2 * std::numbers::pi * hz * static_cast<double>(i) / rate));
  return x;
}

std::vector<float> run(int in_rate, const std::vector<float>& x, std::size_t block) {
  StreamingResampler r(in_rate, 16000);
  std::vector<float> out;
  for (std::size_t i = 0; i < x.size(); i += block)
    r.process(std::span<const float>(x).subspan(i, std::min(block, x.size() - i)), out);
  r.finish(out);
  return out;
}

}  // namespace

TEST_CASE("resampler: a 1 kHz sine keeps amplitude and phase (no delay) from 22.05/32/48 kHz",
          "[speech][resampler]") {
  for (int rate : {22050, 32000, 44100, 48000, 16000}) {
    const auto x = sine(rate, 1000.0, 1.0);
    const auto y = run(rate, x, 512);
    REQUIRE(y.size() == 16000);
    double max_err = 0;
    // Away from the edges (where the kernel runs past the signal) the output is the sine itself.
    for (std::size_t j = 200; j + 200 < y.size(); ++j) {
      const double want = 0.5 * std::sin(2 * std::numbers::pi * 1000.0 * static_cast<double>(j) / 16000);
      max_err = std::max(max_err, std::abs(y[j] - want));
    }
    INFO("input rate " << rate);
    CHECK(max_err < 2e-3);  // -48 dB relative to the tone: the 16-bit path resolves 3e-5
  }
}

TEST_CASE("resampler: content above the new Nyquist frequency is removed", "[speech][resampler]") {
  // 12 kHz at 48 kHz would alias to 4 kHz at 16 kHz.
  const auto x = sine(48000, 12000.0, 0.5);
  const auto y = run(48000, x, 480);
  double rms = 0;
  for (std::size_t j = 200; j + 200 < y.size(); ++j) rms += double(y[j]) * y[j];
  rms = std::sqrt(rms / static_cast<double>(y.size() - 400));
  CHECK(20 * std::log10(rms / (0.5 / std::sqrt(2.0))) < -60.0);
}

TEST_CASE("resampler: output does not depend on the block size", "[speech][resampler]") {
  const auto x = sine(44100, 440.0, 0.3);
  const auto whole = run(44100, x, x.size());
  for (std::size_t block : {1u, 7u, 64u, 441u}) {
    const auto y = run(44100, x, block);
    REQUIRE(y.size() == whole.size());
    for (std::size_t j = 0; j < y.size(); ++j) REQUIRE(y[j] == whole[j]);
  }
}

TEST_CASE("resampler: streaming look-ahead is the kernel half width", "[speech][resampler]") {
  StreamingResampler r(48000, 16000);
  std::vector<float> out;
  const std::vector<float> x(4800, 0.25f);
  r.process(x, out);
  // Outputs j with 3 j + half < 4800 are out; the rest waits for more input.
  const auto expected = static_cast<std::size_t>((4800 - r.half_width() - 1) / 3 + 1);
  CHECK(out.size() == expected);
  CHECK(r.half_width() < 64);  // < 1.4 ms at 48 kHz
  r.finish(out);
  CHECK(out.size() == 1600);
  CHECK(out[800] == Approx(0.25f).margin(1e-3));  // unity gain at DC
}

TEST_CASE("resampler: non-finite samples are decoded as silence and counted", "[speech][resampler]") {
  StreamingResampler r(16000, 16000);
  std::vector<float> out;
  const std::vector<float> x = {0.1f, NAN, INFINITY, -0.1f};
  r.process(x, out);
  CHECK(r.nonfinite_samples() == 2);
  REQUIRE(out.size() == 4);
  CHECK(out[1] == 0.0f);
  CHECK(out[2] == 0.0f);
  StreamingResampler d(48000, 16000);
  std::vector<float> y;
  d.process(std::vector<float>(1000, NAN), y);
  d.finish(y);
  CHECK(d.nonfinite_samples() == 1000);
  for (float v : y) REQUIRE(v == 0.0f);
}

TEST_CASE("resampler: rates outside 8-384 kHz are refused", "[speech][resampler]") {
  CHECK_THROWS_AS(StreamingResampler(0, 16000), std::invalid_argument);
  CHECK_THROWS_AS(StreamingResampler(48000, 4000), std::invalid_argument);
  CHECK_THROWS_AS(StreamingResampler(400000, 16000), std::invalid_argument);
}

TEST_CASE("resampler: a whole clip converts as the stream does, to any rate", "[speech][resampler]") {
  // Playback: espeak-ng's 22.05 kHz to a 48 kHz device; the bench: 48 kHz to 44.1 kHz.
  for (auto [from, to] : {std::pair{22050, 48000}, std::pair{48000, 44100}, std::pair{48000, 16000}}) {
    const auto x = sine(from, 1000.0, 0.5);
    const std::vector<float> y = jali::resample_clip(x, from, to);
    REQUIRE(y.size() == static_cast<std::size_t>(std::llround(static_cast<double>(x.size()) * to / from)));
    StreamingResampler r(from, to);
    std::vector<float> streamed;
    r.process(x, streamed);
    r.finish(streamed);
    CHECK(streamed == y);
    double max_err = 0;
    for (std::size_t j = 200; j + 200 < y.size(); ++j)
      max_err = std::max(max_err, std::abs(y[j] - 0.5 * std::sin(2 * std::numbers::pi * 1000.0 * static_cast<double>(j) / to)));
    INFO(from << " -> " << to);
    CHECK(max_err < 2e-3);
  }
  const std::vector<float> same{0.5f, -0.25f};
  CHECK(jali::resample_clip(same, 48000, 48000) == same);
}
