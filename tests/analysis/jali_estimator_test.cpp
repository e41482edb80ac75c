// JA/LI from audio (paper §4.3): the z-score map, running statistics, the candidate rule,
// per-phoneme measurement, overrides, forgetting, streaming == offline, and the
// acceptance check: a sentence said quietly then loudly gives clearly higher JA and LI
// over the loud half (tests/data/jali_quiet_loud, see its README).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "analysis/analyse_clip.h"
#include "analysis/feature_extractor.h"
#include "analysis/jali_estimator.h"
#include "analysis/jali_map.h"
#include "analysis/phoneme_measurer.h"
#include "analysis/running_stats.h"
#include "arpabet_events.h"
#include "support/test_data.h"

namespace {

using jali::FeatureFrame;
using jali::JaliKey;
using jali::MediaTime;
using jali::Phoneme;
using jali::PhonemeEvent;
using jali::Stress;

std::vector<FeatureFrame> analyse(const jali::test::TestAudio& a) {
  jali::FeatureConfig c;
  c.sample_rate = a.sample_rate;
  jali::FeatureExtractor ex(c);
  std::vector<FeatureFrame> frames(ex.max_frames(a.samples.size()) + ex.max_flush_frames());
  std::size_t n = ex.process(a.samples, frames);
  n += ex.flush(std::span(frames).subspan(n));
  frames.resize(n);
  return frames;
}

PhonemeEvent ev(Phoneme p, double s, double e, Stress st = Stress::None) {
  PhonemeEvent x;
  x.phoneme = p;
  x.stress = st;
  x.start = MediaTime(s);
  x.end = MediaTime(e);
  return x;
}

const std::string kQuietLoud = jali::test::test_data("jali_quiet_loud/quiet_then_loud");
constexpr double kLoudStarts = 4.228027;  // duration of the quiet half (README)

struct Halves {
  double ja_quiet = 0, li_quiet = 0, ja_loud = 0, li_loud = 0;
  int quiet = 0, loud = 0;
};

Halves halves(const std::vector<JaliKey>& keys) {
  Halves h;
  for (const auto& k : keys) {
    if (k.t.seconds < kLoudStarts) {
      h.ja_quiet += k.ja; h.li_quiet += k.li; ++h.quiet;
    } else {
      h.ja_loud += k.ja; h.li_loud += k.li; ++h.loud;
    }
  }
  h.ja_quiet /= h.quiet; h.li_quiet /= h.quiet; h.ja_loud /= h.loud; h.li_loud /= h.loud;
  return h;
}

}  // namespace

TEST_CASE("the z-score map meets Tables 1-3 and is continuous and monotone", "[analysis][jali]") {
  CHECK(jali::jali_value_from_z(-5.0) == Approx(0.1));
  CHECK(jali::jali_value_from_z(5.0) == Approx(0.9));
  for (double z = -3.0; z <= -1.0; z += 0.01) {
    CHECK(jali::jali_value_from_z(z) >= 0.1 - 1e-12);
    CHECK(jali::jali_value_from_z(z) <= 0.2 + 1e-12);
  }
  for (double z = -0.35; z <= 0.35; z += 0.01) {
    CHECK(jali::jali_value_from_z(z) >= 0.3 - 1e-12);
    CHECK(jali::jali_value_from_z(z) <= 0.6 + 1e-12);
  }
  for (double z = 1.0; z <= 3.0; z += 0.01) {
    CHECK(jali::jali_value_from_z(z) >= 0.7 - 1e-12);
    CHECK(jali::jali_value_from_z(z) <= 0.9 + 1e-12);
  }
  double prev = jali::jali_value_from_z(-4.0);
  for (double z = -4.0; z <= 4.0; z += 0.001) {
    const double v = jali::jali_value_from_z(z);
    CHECK(v >= prev);
    CHECK(v - prev < 0.001);  // no jumps: slope <= 0.3 / 0.65 per unit z
    prev = v;
  }
  CHECK(jali::jali_value_from_z(std::nan("")) == Approx(0.45));
}

TEST_CASE("running statistics are numerically stable and forget on request", "[analysis][jali]") {
  jali::RunningStats s;
  // Large offset, small spread: the naive sum-of-squares formula loses all digits here.
  const double offset = 1e9;
  for (int i = 0; i < 1000; ++i) s.add(offset + (i % 2 ? 1.0 : -1.0));
  CHECK(s.mean() == Approx(offset));
  CHECK(s.stdev() == Approx(1.0).epsilon(1e-9));
  CHECK(s.min() == offset - 1.0);
  CHECK(s.max() == offset + 1.0);
  CHECK(s.count() == 1000);

  jali::RunningStats f;
  for (int i = 0; i < 100; ++i) f.add(60.0);
  for (int i = 0; i < 100; ++i) {
    f.decay(0.8);
    f.add(80.0);
  }
  CHECK(f.mean() == Approx(80.0).margin(1e-6));  // the old level is forgotten

  jali::RunningStats p;
  p.seed(70.0, 4.0, 3.0);
  CHECK(p.count() == 0);
  p.add(70.0);
  CHECK(p.mean() == Approx(70.0));
  CHECK(p.stdev() == Approx(std::sqrt(3.0 * 16.0 / 4.0)));
}

TEST_CASE("candidates are stressed vowels and fricatives/plosives next to them", "[analysis][jali]") {
  const jali::JaliEstimatorConfig c;
  using K = jali::CandidateKind;
  const std::vector<PhonemeEvent> e = {
      ev(Phoneme::s, 0.0, 0.1),                    // before a stressed vowel → fricative
      ev(Phoneme::AA, 0.1, 0.2, Stress::Primary),  // stressed vowel
      ev(Phoneme::p, 0.2, 0.3),                    // after a stressed vowel → plosive
      ev(Phoneme::AX, 0.3, 0.4),                   // unstressed vowel → none
      ev(Phoneme::t, 0.4, 0.5),                    // before a secondary-stressed vowel
      ev(Phoneme::IH, 0.5, 0.6, Stress::Secondary),
      ev(Phoneme::m, 0.6, 0.7),                    // nasal: never a candidate
      ev(Phoneme::f, 0.7, 0.8),                    // last: depends on what follows
  };
  CHECK(jali::candidate_kind(e, 0, true, c) == K::Fricative);
  CHECK(jali::candidate_kind(e, 1, true, c) == K::Vowel);
  CHECK(jali::candidate_kind(e, 2, true, c) == K::Plosive);
  CHECK(jali::candidate_kind(e, 3, true, c) == K::None);
  CHECK(jali::candidate_kind(e, 4, true, c) == K::Plosive);
  CHECK(jali::candidate_kind(e, 5, true, c) == K::Vowel);
  CHECK(jali::candidate_kind(e, 6, true, c) == K::None);
  CHECK_FALSE(jali::candidate_kind(std::span(e).first(8), 7, false, c).has_value());
  CHECK(jali::candidate_kind(e, 7, true, c) == K::None);
  jali::JaliEstimatorConfig primary_only;
  primary_only.secondary_stress_counts = false;
  CHECK(jali::candidate_kind(e, 5, true, primary_only) == K::None);
  CHECK(jali::candidate_kind(e, 4, true, primary_only) == K::None);
}

TEST_CASE("phoneme measurements: interval, voiced-only F0, short phonemes, partial", "[analysis][jali]") {
  std::vector<FeatureFrame> f;
  for (int k = 0; k < 20; ++k) {
    FeatureFrame x;
    x.t = MediaTime(0.01 * k);
    x.intensity_db = static_cast<float>(60 + k);
    x.hf_intensity_db = static_cast<float>(30 + k);
    x.voiced = k % 2 == 0;
    x.f0_hz = x.voiced ? static_cast<float>(100 + k) : 0.0f;
    f.push_back(x);
  }
  auto m = jali::measure_frames(f, MediaTime(0.05), MediaTime(0.10));  // frames 5..9
  CHECK(m.complete);
  CHECK(m.frames == 5);
  CHECK(m.intensity_db.mean == Approx(67.0));
  CHECK(m.intensity_db.min == 65.0f);
  CHECK(m.intensity_db.max == 69.0f);
  CHECK(m.f0_hz.count == 2);  // frames 6 and 8
  CHECK(m.f0_hz.mean == Approx(107.0));
  CHECK(m.hf_intensity_db.mean == Approx(37.0));
  auto s = jali::measure_frames(f, MediaTime(0.071), MediaTime(0.074));  // inside one step
  CHECK(s.frames == 1);
  CHECK(s.intensity_db.mean == 67.0f);  // nearest frame to 0.0725 is t = 0.07

  jali::PhonemeMeasurer pm(0.01, 1.0);
  pm.push_frames(std::span(f).first(8));
  auto partial = pm.measure(MediaTime(0.05), MediaTime(0.10));
  CHECK_FALSE(partial.complete);
  CHECK(partial.frames == 3);  // 5, 6, 7 so far
  pm.push_frames(std::span(f).subspan(8));
  auto full = pm.measure(MediaTime(0.05), MediaTime(0.10));
  CHECK(full.complete);
  CHECK(full.intensity_db.mean == m.intensity_db.mean);
}

TEST_CASE("JA and LI are clearly higher over the loud half of one performance", "[analysis][jali]") {
  const auto audio = jali::test::read_wav(kQuietLoud + ".wav");
  const auto events = jali::test::read_native_events(kQuietLoud + ".native.tsv");
  const auto frames = analyse(audio);
  REQUIRE(events.size() > 80);
  const jali::JaliEstimatorConfig config;
  for (auto mode : {jali::StatsMode::Global, jali::StatsMode::Running}) {
    const auto keys = jali::estimate_jali_keys(events, frames, mode, config);
    const Halves h = halves(keys);
    std::printf("JA/LI %s: quiet half %d keys JA %.3f LI %.3f | loud half %d keys JA %.3f LI %.3f\n",
                mode == jali::StatsMode::Global ? "global " : "running", h.quiet, h.ja_quiet, h.li_quiet,
                h.loud, h.ja_loud, h.li_loud);
    CHECK(h.quiet >= 10);
    CHECK(h.loud >= 10);
    CHECK(h.ja_loud > h.ja_quiet + 0.2);
    CHECK(h.li_loud > h.li_quiet + 0.2);
    for (const auto& k : keys) {
      CHECK(k.ja >= 0.1f);
      CHECK(k.ja <= 0.9f);
      CHECK(k.li >= 0.1f);
      CHECK(k.li <= 0.9f);
    }
  }
}

TEST_CASE("streaming keys equal offline running keys whatever the arrival order", "[analysis][jali]") {
  const auto audio = jali::test::read_wav(kQuietLoud + ".wav");
  const auto events = jali::test::read_native_events(kQuietLoud + ".native.tsv");
  const auto frames = analyse(audio);
  jali::JaliEstimatorConfig config;
  config.forgetting_seconds = 3.0;
  const auto offline = jali::estimate_jali_keys(events, frames, jali::StatsMode::Running, config);
  REQUIRE(offline.size() > 20);

  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    jali::JaliEstimator est(config, 0.01, 64);
    std::vector<JaliKey> keys, out(4);
    std::size_t fi = 0, ei = 0;
    std::uniform_int_distribution<int> coin(0, 2);
    while (fi < frames.size() || ei < events.size()) {
      const int c = coin(rng);
      if (c == 0 && ei < events.size()) {
        // Phonemes may run ahead of the audio (TTS) or lag behind it (recognizer)...
        if (est.push_phoneme(events[ei])) ++ei;
      } else if (fi < frames.size()) {
        const std::size_t n = std::min<std::size_t>(frames.size() - fi, 1 + rng() % 30);
        est.push_frames(std::span(frames).subspan(fi, n));
        fi += n;
      } else if (ei < events.size() && est.push_phoneme(events[ei])) {
        ++ei;
      }
      std::size_t got;
      while ((got = est.poll(out)) > 0) keys.insert(keys.end(), out.begin(), out.begin() + static_cast<long>(got));
    }
    est.end_stream();
    std::size_t got;
    while ((got = est.poll(out)) > 0) keys.insert(keys.end(), out.begin(), out.begin() + static_cast<long>(got));
    REQUIRE(keys.size() == offline.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
      CHECK(keys[i].t == offline[i].t);
      CHECK(keys[i].ja == offline[i].ja);
      CHECK(keys[i].li == offline[i].li);
    }
  }
}

TEST_CASE("forgetting follows a speaker who moves from mumbling to shouting", "[analysis][jali]") {
  // Synthetic: 30 stressed vowels at 55 dB, then 30 at 75 dB, one per 0.5 s.
  std::vector<PhonemeEvent> events;
  std::vector<FeatureFrame> frames;
  for (int i = 0; i < 60; ++i) events.push_back(ev(Phoneme::AA, 0.5 * i, 0.5 * i + 0.2, Stress::Primary));
  for (int k = 0; k < 3000; ++k) {
    FeatureFrame f;
    f.t = MediaTime(0.01 * k);
    f.intensity_db = k < 1500 ? 55.0f + (k % 7) * 0.3f : 75.0f + (k % 7) * 0.3f;
    f.voiced = true;
    f.f0_hz = 120.0f;
    frames.push_back(f);
  }
  jali::JaliEstimatorConfig remember, forget;
  forget.forgetting_seconds = 2.0;
  const auto a = jali::estimate_jali_keys(events, frames, jali::StatsMode::Running, remember);
  const auto b = jali::estimate_jali_keys(events, frames, jali::StatsMode::Running, forget);
  REQUIRE(a.size() == 60);
  REQUIRE(b.size() == 60);
  CHECK(a[30].ja >= 0.7f);  // the jump to shouting is emphatic either way
  CHECK(b[30].ja >= 0.7f);
  // Long after, without forgetting the loud level still looks loud against the whole
  // history; with forgetting, shouting has become the new normal.
  CHECK(a[59].ja > 0.6f);
  CHECK(b[59].ja == Approx(0.45).margin(0.1));
}

TEST_CASE("animator overrides win", "[analysis][jali]") {
  const std::vector<PhonemeEvent> events = {ev(Phoneme::AA, 0.0, 0.2, Stress::Primary),
                                            ev(Phoneme::s, 0.2, 0.3), ev(Phoneme::IY, 0.3, 0.5, Stress::Primary)};
  std::vector<FeatureFrame> frames;
  for (int k = 0; k < 60; ++k) {
    FeatureFrame f;
    f.t = MediaTime(0.01 * k);
    f.intensity_db = 60.0f + k;
    f.hf_intensity_db = 30.0f + k;
    f.voiced = true;
    f.f0_hz = 100.0f + k;
    frames.push_back(f);
  }
  jali::JaliEstimatorConfig c;
  c.ja_override = 0.25f;
  c.li_override = 0.8f;
  for (auto mode : {jali::StatsMode::Global, jali::StatsMode::Running}) {
    const auto keys = jali::estimate_jali_keys(events, frames, mode, c);
    REQUIRE(keys.size() == 3);
    for (const auto& k : keys) {
      CHECK(k.ja == 0.25f);
      CHECK(k.li == 0.8f);
    }
  }
  jali::JaliEstimatorConfig bad;
  bad.ja_override = 1.5f;
  CHECK_THROWS_WITH(jali::estimate_jali_keys(events, frames, jali::StatsMode::Global, bad),
                    Catch::Contains("ja_override"));
}

TEST_CASE("JA/LI hold between keys", "[analysis][jali]") {
  const std::vector<JaliKey> keys = {{MediaTime(1.0), 0.2f, 0.3f}, {MediaTime(2.0), 0.8f, 0.7f}};
  const jali::JaliEstimatorConfig c;
  CHECK(jali::jali_at(keys, MediaTime(0.5), c).ja == c.initial_ja);
  CHECK(jali::jali_at(keys, MediaTime(1.0), c).ja == 0.2f);
  CHECK(jali::jali_at(keys, MediaTime(1.99), c).li == 0.3f);
  CHECK(jali::jali_at(keys, MediaTime(5.0), c).ja == 0.8f);
  CHECK(jali::jali_at(keys, MediaTime(5.0), c).t == MediaTime(5.0));
  jali::JaliEstimatorConfig o;
  o.li_override = 0.9f;
  CHECK(jali::jali_at({}, MediaTime(0.0), o).li == 0.9f);
}

TEST_CASE("analyse_clip's two passes equal Praat's whole-sound peak rule", "[analysis]") {
  const auto a = jali::test::read_wav(kQuietLoud + ".wav");
  jali::FeatureConfig c;
  c.sample_rate = a.sample_rate;
  jali::AnalysisSummary one, two;
  const auto single = jali::analyse_clip(a.samples, c, false, &one);
  const auto twice = jali::analyse_clip(a.samples, c, true, &two);
  REQUIRE(single.size() == twice.size());
  CHECK(two.pitch_peak == one.pitch_peak);  // the final running peak is the clip's peak
  // The quiet half is analysed against the loud half's peak: fewer voiced frames there.
  int v1 = 0, v2 = 0;
  for (std::size_t i = 0; i < single.size(); ++i)
    if (single[i].t.seconds < kLoudStarts) {
      v1 += single[i].voiced;
      v2 += twice[i].voiced;
    }
  CHECK(v2 < v1);
}
