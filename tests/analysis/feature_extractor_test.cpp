// FeatureExtractor: block-size independence (bit-identical frames), frame grid, latency
// contract, configuration errors and bad audio (NaN/Inf, DC, clipping, silence, tiny files).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/feature_extractor.h"
#include "support/corpus_readers.h"

namespace {

using jali::FeatureFrame;

jali::FeatureConfig config_for(int rate) {
  jali::FeatureConfig c;
  c.sample_rate = rate;
  return c;
}

// Feeds `x` in blocks whose sizes come from `next_size`, then flushes.
template <typename NextSize>
std::vector<FeatureFrame> run_blocks(const jali::FeatureConfig& c, const std::vector<float>& x,
                                     NextSize next_size, jali::AnalysisSummary* summary = nullptr) {
  jali::FeatureExtractor ex(c);
  std::vector<FeatureFrame> all, out;
  std::size_t i = 0;
  while (i < x.size()) {
    const std::size_t n = std::min(next_size(), x.size() - i);
    out.resize(ex.max_frames(n));
    const std::size_t got = ex.process(std::span(x).subspan(i, n), out);
    all.insert(all.end(), out.begin(), out.begin() + static_cast<long>(got));
    i += n;
  }
  out.resize(ex.max_flush_frames());
  const std::size_t got = ex.flush(out);
  all.insert(all.end(), out.begin(), out.begin() + static_cast<long>(got));
  if (summary) *summary = ex.summary();
  return all;
}

std::vector<FeatureFrame> run_whole(const jali::FeatureConfig& c, const std::vector<float>& x,
                                    jali::AnalysisSummary* summary = nullptr) {
  return run_blocks(c, x, [&] { return std::max<std::size_t>(x.size(), 1); }, summary);
}

bool identical(const FeatureFrame& a, const FeatureFrame& b) {
  return std::memcmp(&a.t.seconds, &b.t.seconds, sizeof(double)) == 0 &&
         std::memcmp(&a.f0_hz, &b.f0_hz, sizeof(float)) == 0 && a.voiced == b.voiced &&
         std::memcmp(&a.intensity_db, &b.intensity_db, sizeof(float)) == 0 &&
         std::memcmp(&a.hf_intensity_db, &b.hf_intensity_db, sizeof(float)) == 0;
}

void require_identical(const std::vector<FeatureFrame>& a, const std::vector<FeatureFrame>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("frame " << i);
    REQUIRE(identical(a[i], b[i]));
  }
}

std::vector<float> tone(int rate, double seconds, double f0, double amplitude) {
  std::vector<float> x(static_cast<std::size_t>(rate * seconds));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / rate;
    // A few harmonics, like a voiced sound.
    double v = 0.0;
    for (int h = 1; h <= 5; ++h) v += std::sin(2.0 * std::numbers::pi * f0 * h * t) / h;
    x[i] = static_cast<float>(amplitude * v / 2.3);
  }
  return x;
}

}  // namespace

TEST_CASE("random block sizes give bit-identical frames", "[analysis][determinism]") {
  for (const char* id : {"espeak_loud_emphatic", "human_alsa_front_left", "festival_slt_question"}) {
    const auto audio = jali::test::read_corpus_wav(id);
    const int rate = audio.sample_rate;
    const auto& x = audio.samples;
    const auto c = config_for(rate);
    const auto whole = run_whole(c, x);
    REQUIRE(whole.size() > 100);
    std::mt19937 rng(1234);
    std::uniform_int_distribution<std::size_t> size(1, 4096);
    INFO(id << " random blocks");
    require_identical(whole, run_blocks(c, x, [&] { return size(rng); }));
    for (std::size_t fixed : {std::size_t{1}, std::size_t{7}, std::size_t{64}}) {
      INFO(id << " blocks of " << fixed);
      require_identical(whole, run_blocks(c, x, [&] { return fixed; }));
    }
  }
}

TEST_CASE("bit-identical frames at the extremes of step and intensity window", "[analysis][determinism]") {
  // The longest intensity window over the shortest step keeps ~320 frames' sums open at once;
  // the shortest window over the longest step, windows shorter than a step.
  const auto speech_audio = jali::test::read_corpus_wav("human_alsa_front_left");
  const int rate = speech_audio.sample_rate;
  const auto speech = speech_audio.samples;
  const std::vector<float> x(speech.begin(), speech.begin() + std::min<std::ptrdiff_t>(speech.size(), rate));
  struct Extreme {
    double step, min_pitch;
  };
  for (const Extreme e : {Extreme{0.001, 20.0}, Extreme{0.05, 1000.0}, Extreme{0.003, 75.0}}) {
    auto c = config_for(rate);
    c.step = e.step;
    c.intensity_min_pitch_hz = e.min_pitch;
    INFO("step " << e.step << " s, intensity minimum pitch " << e.min_pitch << " Hz");
    const auto whole = run_whole(c, x);
    REQUIRE(whole.size() == static_cast<std::size_t>(std::floor(1.0 / e.step + 1e-9)) + 1);  // 1 s
    std::mt19937 rng(99);
    std::uniform_int_distribution<std::size_t> size(1, 3000);
    require_identical(whole, run_blocks(c, x, [&] { return size(rng); }));
    require_identical(whole, run_blocks(c, x, [] { return std::size_t{1}; }));
    // Speech is in there: not every frame is at the floor.
    CHECK(std::count_if(whole.begin(), whole.end(), [](const FeatureFrame& f) { return f.intensity_db > 30.0f; }) >
          static_cast<std::ptrdiff_t>(whole.size() / 4));
  }
}

TEST_CASE("frames lie on the step grid up to the last sample", "[analysis]") {
  auto c = config_for(16000);
  c.step = 0.005;
  const auto x = tone(16000, 0.5, 150.0, 0.3);  // 8000 samples: frames 0 .. 100
  const auto f = run_whole(c, x);
  REQUIRE(f.size() == 101);
  for (std::size_t i = 0; i < f.size(); ++i) CHECK(f[i].t.seconds == Approx(0.005 * i).margin(1e-12));
}

TEST_CASE("a clean harmonic tone is voiced at its F0 with no octave jumps", "[analysis]") {
  for (int rate : {16000, 22050, 32000, 44100, 48000}) {
    INFO("rate " << rate);
    const auto f = run_whole(config_for(rate), tone(rate, 1.0, 180.0, 0.3));
    int voiced = 0;
    for (std::size_t i = 5; i + 5 < f.size(); ++i) {
      REQUIRE(f[i].voiced);
      CHECK(f[i].f0_hz == Approx(180.0).epsilon(0.002));
      ++voiced;
    }
    CHECK(voiced > 80);
  }
}

TEST_CASE("frames come out no later than the stated latency", "[analysis][latency]") {
  const int rate = 22050;
  const auto c = config_for(rate);
  jali::FeatureExtractor ex(c);
  const auto x = tone(rate, 1.0, 120.0, 0.3);
  std::vector<FeatureFrame> out(ex.max_frames(1));
  CHECK(ex.latency_seconds() > c.pitch_lookahead_frames * c.step);
  CHECK(ex.latency_seconds() < c.pitch_lookahead_frames * c.step + 0.06);
  for (std::size_t i = 0; i < x.size(); ++i) {
    ex.process(std::span(x).subspan(i, 1), out);
    const double audio_end = static_cast<double>(i + 1) / rate;
    // Every frame whose needs are covered by the audio so far has been emitted.
    CHECK(ex.analysed_until().seconds >= audio_end - ex.latency_seconds() - c.step - 1e-9);
  }
}

TEST_CASE("bad configurations are refused with the field named", "[analysis][config]") {
  auto c = config_for(0);
  CHECK_THROWS_WITH(jali::FeatureExtractor(c), Catch::Contains("sample_rate"));
  c = config_for(16000);
  c.step = 0.0;
  CHECK_THROWS_WITH(jali::FeatureExtractor(c), Catch::Contains("step"));
  c = config_for(16000);
  c.pitch_ceiling_hz = 50.0;
  CHECK_THROWS_WITH(jali::FeatureExtractor(c), Catch::Contains("pitch_ceiling_hz"));
}

TEST_CASE("the high band follows the sample rate and is reported", "[analysis]") {
  auto band = [](int rate) {
    jali::FeatureExtractor ex(config_for(rate));
    return std::pair(ex.summary().hf_low_hz, ex.summary().hf_high_hz);
  };
  CHECK(band(48000) == std::pair(8000.0, 20000.0));
  CHECK(band(32000) == std::pair(8000.0, 16000.0));
  CHECK(band(22050) == std::pair(5512.5, 11025.0));
  CHECK(band(16000) == std::pair(4000.0, 8000.0));
}

TEST_CASE("high-frequency intensity sees a high tone and not a low one", "[analysis]") {
  const int rate = 48000;
  std::vector<float> low(rate), high(rate);
  for (int i = 0; i < rate; ++i) {
    low[static_cast<std::size_t>(i)] = static_cast<float>(0.5 * std::sin(2.0 * std::numbers::pi * 500.0 * i / rate));
    high[static_cast<std::size_t>(i)] = static_cast<float>(0.5 * std::sin(2.0 * std::numbers::pi * 12000.0 * i / rate));
  }
  const auto fl = run_whole(config_for(rate), low);
  const auto fh = run_whole(config_for(rate), high);
  const auto& l = fl[50];
  const auto& h = fh[50];
  // Both at the same overall level (0.5 amplitude: 10 log10(0.125 / 4e-10) = 84.9 dB).
  CHECK(l.intensity_db == Approx(84.95).margin(0.05));
  CHECK(h.intensity_db == Approx(84.95).margin(0.05));
  CHECK(h.hf_intensity_db == Approx(84.95).margin(0.2));
  CHECK(l.hf_intensity_db < h.hf_intensity_db - 70.0);  // leakage of 500 Hz into 8-20 kHz (spec: < -70 dB)
}

TEST_CASE("NaN and Inf samples are counted and analysed as zeros", "[analysis][bad-audio]") {
  const auto x_audio = jali::test::read_corpus_wav("espeak_bilabial");
  const int rate = x_audio.sample_rate;
  auto x = x_audio.samples;
  auto zeroed = x;
  std::size_t bad = 0;
  for (std::size_t i = 1000; i < x.size(); i += 997) {
    x[i] = (bad % 3 == 0) ? std::numeric_limits<float>::quiet_NaN()
           : (bad % 3 == 1) ? std::numeric_limits<float>::infinity()
                            : -std::numeric_limits<float>::infinity();
    zeroed[i] = 0.0f;
    ++bad;
  }
  jali::AnalysisSummary s;
  const auto f = run_whole(config_for(rate), x, &s);
  CHECK(s.nonfinite_samples == static_cast<std::int64_t>(bad));
  require_identical(f, run_whole(config_for(rate), zeroed));
  for (const auto& fr : f) {
    REQUIRE(std::isfinite(fr.f0_hz));
    REQUIRE(std::isfinite(fr.intensity_db));
    REQUIRE(std::isfinite(fr.hf_intensity_db));
  }
}

TEST_CASE("a DC offset changes neither intensity nor voicing much", "[analysis][bad-audio]") {
  const auto x_audio = jali::test::read_corpus_wav("flite_slt_fricative");
  const int rate = x_audio.sample_rate;
  const auto x = x_audio.samples;
  auto dc = x;
  for (float& v : dc) v += 0.25f;
  const auto a = run_whole(config_for(rate), x);
  const auto b = run_whole(config_for(rate), dc);
  REQUIRE(a.size() == b.size());
  float max_db = -1e9f;
  for (const auto& f : a) max_db = std::max(max_db, f.intensity_db);
  int agree = 0, loud = 0;
  double diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    agree += a[i].voiced == b[i].voiced;
    if (a[i].intensity_db > max_db - 30.0 && i > 5 && i + 5 < a.size()) {
      ++loud;
      diff += std::fabs(a[i].intensity_db - b[i].intensity_db);
    }
  }
  CHECK(agree >= 0.95 * a.size());
  CHECK(diff / loud < 0.5);
}

TEST_CASE("clipped audio is counted and still tracked", "[analysis][bad-audio]") {
  const auto x_audio = jali::test::read_corpus_wav("festival_slt_question");
  const int rate = x_audio.sample_rate;
  const auto x = x_audio.samples;
  auto hot = x;
  for (float& v : hot) v = std::clamp(v * 8.0f, -1.0f, 1.0f);
  jali::AnalysisSummary s;
  const auto a = run_whole(config_for(rate), x);
  const auto b = run_whole(config_for(rate), hot, &s);
  CHECK(s.clipped_samples > 1000);
  int both = 0, close = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].voiced && b[i].voiced) {
      ++both;
      close += std::fabs(a[i].f0_hz - b[i].f0_hz) < 0.05 * a[i].f0_hz;
    }
  CHECK(both > 150);
  CHECK(close >= 0.95 * both);
}

TEST_CASE("digital silence is unvoiced at Praat's -300 dB floor", "[analysis][bad-audio]") {
  const std::vector<float> x(16000, 0.0f);
  jali::AnalysisSummary s;
  const auto f = run_whole(config_for(16000), x, &s);
  REQUIRE(f.size() == 101);
  for (const auto& fr : f) {
    CHECK_FALSE(fr.voiced);
    CHECK(fr.f0_hz == 0.0f);
    CHECK(fr.intensity_db == jali::kSilenceDb);
    CHECK(fr.hf_intensity_db == jali::kSilenceDb);
  }
  CHECK(s.pitch_peak == 0.0);
}

TEST_CASE("tiny and empty streams", "[analysis][bad-audio]") {
  const std::vector<float> one{0.5f};
  const auto f = run_whole(config_for(16000), one);
  REQUIRE(f.size() == 1);  // the frame at t = 0
  CHECK(f[0].t.seconds == 0.0);
  CHECK_FALSE(f[0].voiced);
  CHECK(std::isfinite(f[0].intensity_db));

  jali::FeatureExtractor ex(config_for(16000));
  std::vector<FeatureFrame> out(ex.max_flush_frames());
  CHECK(ex.flush(out) == 0);
  // After flush the extractor takes no more audio.
  CHECK(ex.process(one, out) == 0);
}

TEST_CASE("a too small output span drops and counts frames", "[analysis]") {
  const auto x = tone(16000, 1.0, 200.0, 0.3);
  jali::FeatureExtractor ex(config_for(16000));
  std::vector<FeatureFrame> out(10);
  const std::size_t got = ex.process(x, out);
  CHECK(got == 10);
  CHECK(ex.summary().dropped_frames > 50);
}

TEST_CASE("the fixed-lag pitch path equals the whole-sound path on the corpus", "[analysis][praat]") {
  // Praat decides the path once the whole sound is known; we decide frame k when frame
  // k + pitch_lookahead_frames is known. On the dev corpus 3 frames already suffice
  // (docs/analysis.md); the default of 10 must match the whole-sound path exactly.
  for (const char* id : {"espeak_bilabial", "espeak_loud_emphatic", "festival_kal_bilabial", "festival_slt_question",
                         "flite_slt_fricative", "human_alsa_front_left", "human_librivox_0880"}) {
    INFO(id);
    const auto audio = jali::test::read_corpus_wav(id);
    const int rate = audio.sample_rate;
    const auto& x = audio.samples;
    auto whole = config_for(rate);
    whole.pitch_lookahead_frames = 1000;  // longer than any file: the path of the whole sound
    require_identical(run_whole(config_for(rate), x), run_whole(whole, x));
  }
}
