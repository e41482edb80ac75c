// StreamingIntensity (sums kept as the samples arrive) against Praat's definition computed
// directly in double when the frame is due (mean of the window's samples, then the weighted
// mean square of the deviations): the same intensity on speech, under DC offsets that make
// the sums far larger than their difference, at other rates and window lengths, and at the
// clipped windows at both ends of a sound.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "analysis/intensity_window.h"
#include "analysis/streaming_intensity.h"
#include "support/corpus_readers.h"

namespace {

using jali::analysis::IntensityWindow;
using jali::analysis::StreamingIntensity;

// Praat's intensity of the window samples xs[lo, hi) with weights ws, all in double.
double exact_power(std::span<const float> xs, std::span<const float> ws, int lo, int hi) {
  if (hi <= lo) return 0.0;
  double sum = 0.0;
  for (int i = lo; i < hi; ++i) sum += xs[static_cast<std::size_t>(i)];
  const double mean = sum / (hi - lo);
  double swd2 = 0.0, sw = 0.0;
  for (int i = lo; i < hi; ++i) {
    const double d = xs[static_cast<std::size_t>(i)] - mean;
    swd2 += ws[static_cast<std::size_t>(i)] * d * d;
    sw += ws[static_cast<std::size_t>(i)];
  }
  return sw > 0.0 ? swd2 / sw : 0.0;
}

struct Compared {
  int frames = 0;
  double worst_relative = 0.0;  // |streaming - exact| / exact, over frames with power > 0
  int zero_mismatches = 0;      // frames where one is 0 and the other is not
};

// Every frame of x (step 10 ms), its end known from the start (as after flush()).
Compared compare(const std::vector<float>& x, double fs, double min_pitch = 100.0) {
  const IntensityWindow window(fs, min_pitch);
  StreamingIntensity streaming(window, fs, 0.01, 64);
  const int half = window.half();
  const auto n = static_cast<std::int64_t>(x.size());
  // Room on both sides: the reference reads 2 half + 1 samples around each centre.
  const std::int64_t pad = 2 * half + streaming.chunk();
  std::vector<float> padded(static_cast<std::size_t>(pad), 0.0f);
  padded.insert(padded.end(), x.begin(), x.end());
  padded.resize(padded.size() + static_cast<std::size_t>(pad), 0.0f);
  const auto at = [&](std::int64_t i, std::int64_t count) {
    return std::span<const float>(padded).subspan(static_cast<std::size_t>(pad + i), static_cast<std::size_t>(count));
  };
  Compared c;
  const auto last = static_cast<std::int64_t>(std::floor(static_cast<double>(n) / fs / 0.01 + 1e-9));
  for (std::int64_t k = 0; k <= last; ++k) {
    const std::int64_t end = streaming.window_end(k, n);
    while (streaming.added_until() + streaming.chunk() <= end)
      streaming.add_chunk(at(streaming.added_until(), streaming.chunk()), k, n);
    const std::int64_t added = streaming.added_until();
    const double p = streaming.power(k, at(added, std::max<std::int64_t>(0, end - added)), n);

    const std::int64_t lo_index = streaming.centre(k) - half;
    const int lo = lo_index < 0 ? static_cast<int>(-lo_index) : 0;
    const int hi = static_cast<int>(std::min<std::int64_t>(2 * half + 1, n - lo_index));
    const double q = exact_power(at(lo_index, 2 * half + 1), window.weights(), lo, hi);
    ++c.frames;
    if (q > 0.0 && p > 0.0)
      c.worst_relative = std::max(c.worst_relative, std::fabs(p - q) / q);
    else if ((q > 0.0) != (p > 0.0))
      ++c.zero_mismatches;
  }
  return c;
}

}  // namespace

TEST_CASE("streaming intensity equals the two-pass window on speech", "[analysis][intensity]") {
  for (const char* id : {"human_alsa_front_left", "festival_slt_question", "espeak_loud_emphatic", "human_librivox_0880"}) {
    const auto audio = jali::test::read_corpus_wav(id);
    const int rate = audio.sample_rate;
    const auto& x = audio.samples;
    const Compared c = compare(x, rate);
    INFO(id << ": " << c.frames << " frames, worst relative difference " << c.worst_relative);
    CHECK(c.frames > 50);
    CHECK(c.zero_mismatches == 0);
    CHECK(c.worst_relative < 1e-5);  // float sums of small deviations (1e-5 = 4e-5 dB)
  }
}

TEST_CASE("streaming intensity keeps its digits under a DC offset", "[analysis][intensity][bad-audio]") {
  const auto speech_audio = jali::test::read_corpus_wav("human_alsa_front_left");
  const int rate = speech_audio.sample_rate;
  const auto speech = speech_audio.samples;
  SECTION("quiet speech on a large constant offset") {
    // The sums of x^2 are ~2500x the mean-subtracted power, far more in the pauses: a
    // one-pass sum of x^2 in float would keep no digit of it.
    std::vector<float> x(speech.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5f + 0.01f * speech[i];
    const Compared c = compare(x, rate);
    INFO(c.worst_relative);
    CHECK(c.zero_mismatches == 0);
    CHECK(c.worst_relative < 1e-5);
  }
  SECTION("an offset that steps from -0.6 to 0.6 mid-sound, with a faint tone") {
    std::vector<float> x(speech.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = (i < x.size() / 2 ? -0.6f : 0.6f) +
             static_cast<float>(1e-3 * std::sin(2.0 * std::numbers::pi * 220.0 * static_cast<double>(i) / rate));
    const Compared c = compare(x, rate);
    INFO(c.worst_relative);
    CHECK(c.zero_mismatches == 0);
    CHECK(c.worst_relative < 1e-5);
  }
  SECTION("a constant window is exactly silent (Praat's -300 dB)") {
    const std::vector<float> x(48000, 0.25f);
    const Compared c = compare(x, rate);
    CHECK(c.zero_mismatches == 0);
    CHECK(c.worst_relative == 0.0);
  }
}

TEST_CASE("streaming intensity at other rates, window lengths and ends", "[analysis][intensity]") {
  std::mt19937 gen(7);
  std::normal_distribution<float> noise(0.0f, 0.1f);
  for (const double fs : {16000.0, 22050.0, 44100.0}) {
    for (const double min_pitch : {75.0, 100.0, 500.0}) {
      // Lengths that end on, just after and just before a chunk boundary, shorter than a window too.
      for (const std::size_t length : {std::size_t{640}, std::size_t{6401}, std::size_t{12799}}) {
        std::vector<float> x(length);
        for (float& v : x) v = noise(gen);
        const Compared c = compare(x, fs, min_pitch);
        INFO(fs << " Hz, minimum pitch " << min_pitch << ", " << length << " samples: " << c.worst_relative);
        CHECK(c.zero_mismatches == 0);
        CHECK(c.worst_relative < 1e-5);
      }
    }
  }
}

TEST_CASE("digital silence has zero streaming intensity", "[analysis][intensity][bad-audio]") {
  const std::vector<float> x(48000, 0.0f);
  const Compared c = compare(x, 48000.0);
  CHECK(c.frames == 101);
  CHECK(c.zero_mismatches == 0);
  CHECK(c.worst_relative == 0.0);
}
