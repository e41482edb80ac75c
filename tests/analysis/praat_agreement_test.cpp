// Our streaming F0 / voicing / intensity against Praat's "To Pitch" (75-600 Hz) and
// "To Intensity" (100 Hz) on every file of the dev corpus (tests/data/corpus/*.praat.tsv,
// made by tools/praat_reference.praat; see the corpus README). Acceptance figures of
// voicing agreement >= 95 % of frames; on frames voiced in both, median
// |dF0|/F0 <= 1 % and gross errors (> 20 %) <= 2 %; mean |d intensity| <= 0.5 dB over
// frames within 40 dB of the file's maximum. Printed per file and overall.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/feature_extractor.h"
#include "support/corpus_readers.h"
#include "support/test_data.h"

namespace {

std::vector<jali::FeatureFrame> analyse(const jali::test::TestAudio& a, double global_peak,
                                        jali::AnalysisSummary* summary) {
  jali::FeatureConfig c;
  c.sample_rate = a.sample_rate;
  c.pitch_global_peak = global_peak;
  jali::FeatureExtractor ex(c);
  std::vector<jali::FeatureFrame> frames(ex.max_frames(a.samples.size()) + ex.max_flush_frames());
  std::size_t n = ex.process(a.samples, frames);
  n += ex.flush(std::span(frames).subspan(n));
  frames.resize(n);
  *summary = ex.summary();
  return frames;
}

struct Agreement {
  int frames = 0, voicing_agree = 0, both_voiced = 0, gross = 0, intensity_frames = 0, hf_frames = 0;
  std::vector<double> rel_errors;
  double intensity_abs_sum = 0.0, hf_abs_sum = 0.0;

  void add(const Agreement& o) {
    frames += o.frames; voicing_agree += o.voicing_agree; both_voiced += o.both_voiced; gross += o.gross;
    intensity_frames += o.intensity_frames; hf_frames += o.hf_frames;
    rel_errors.insert(rel_errors.end(), o.rel_errors.begin(), o.rel_errors.end());
    intensity_abs_sum += o.intensity_abs_sum; hf_abs_sum += o.hf_abs_sum;
  }
  double voicing() const { return frames ? 100.0 * voicing_agree / frames : 0.0; }
  double median_rel() const {
    if (rel_errors.empty()) return 0.0;
    std::vector<double> v = rel_errors;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return 100.0 * v[v.size() / 2];
  }
  double gross_pct() const { return both_voiced ? 100.0 * gross / both_voiced : 0.0; }
  double intensity_mae() const { return intensity_frames ? intensity_abs_sum / intensity_frames : 0.0; }
  double hf_mae() const { return hf_frames ? hf_abs_sum / hf_frames : 0.0; }
};

// same_band: our high band equals Praat's reference band (8 kHz .. min(20 kHz, Nyquist)).
Agreement compare(const std::vector<jali::FeatureFrame>& ours, const std::vector<jali::test::PraatRow>& ref,
                  bool same_band) {
  Agreement a;
  double max_db = -1e9, max_hf = -1e9;
  for (const auto& r : ref) {
    if (!std::isnan(r.intensity)) max_db = std::max(max_db, r.intensity);
    if (!std::isnan(r.hf)) max_hf = std::max(max_hf, r.hf);
  }
  const std::size_t n = std::min(ours.size(), ref.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto& o = ours[i];
    const auto& r = ref[i];
    REQUIRE(std::fabs(o.t.seconds - r.t) < 1e-6);
    const bool rv = r.f0 > 0.0;
    ++a.frames;
    if (rv == o.voiced) ++a.voicing_agree;
    if (rv && o.voiced) {
      ++a.both_voiced;
      const double rel = std::fabs(o.f0_hz - r.f0) / r.f0;
      a.rel_errors.push_back(rel);
      if (rel > 0.2) ++a.gross;
    }
    if (!std::isnan(r.intensity) && r.intensity >= max_db - 40.0) {
      ++a.intensity_frames;
      a.intensity_abs_sum += std::fabs(o.intensity_db - r.intensity);
    }
    if (same_band && !std::isnan(r.hf) && r.hf >= max_hf - 40.0) {
      ++a.hf_frames;
      a.hf_abs_sum += std::fabs(o.hf_intensity_db - r.hf);
    }
  }
  return a;
}

std::vector<std::string> corpus_ids() {
  std::vector<std::string> ids;
  for (const auto& e : std::filesystem::directory_iterator(jali::test::corpus_dir())) {
    const std::string name = e.path().filename().string();
    const std::string suffix = ".praat.tsv";
    if (name.size() > suffix.size() && name.ends_with(suffix)) ids.push_back(name.substr(0, name.size() - suffix.size()));
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

void print(const char* label, const Agreement& a) {
  std::printf("%-26s frames %4d  voicing %6.2f %%  median dF0 %5.2f %%  gross %5.2f %% (%d/%d)  "
              "intensity MAE %5.3f dB (%d)  HF MAE %5.2f dB (%d)\n",
              label, a.frames, a.voicing(), a.median_rel(), a.gross_pct(), a.gross, a.both_voiced,
              a.intensity_mae(), a.intensity_frames, a.hf_mae(), a.hf_frames);
}

void check_corpus(double (*peak_for)(const jali::test::TestAudio&), const char* mode) {
  const auto ids = corpus_ids();
  REQUIRE(ids.size() >= 7);
  Agreement total;
  std::printf("Praat agreement, %s:\n", mode);
  for (const auto& id : ids) {
    const std::string base = jali::test::corpus(id);
    const auto audio = jali::test::read_corpus_wav(id);
    const auto ref = jali::test::read_praat_tsv(base + ".praat.tsv");
    jali::AnalysisSummary summary;
    const auto ours = analyse(audio, peak_for(audio), &summary);
    // Same frame grid as the reference: t = 0, 0.01, ... up to the end of the sound.
    CHECK(ours.size() == ref.size());
    const Agreement a = compare(ours, ref, summary.hf_low_hz == 8000.0);
    print(id.c_str(), a);
    total.add(a);
  }
  print("OVERALL", total);
  CHECK(total.voicing() >= 95.0);
  CHECK(total.median_rel() <= 1.0);
  CHECK(total.gross_pct() <= 2.0);
  CHECK(total.intensity_mae() <= 0.5);
}

}  // namespace

TEST_CASE("streaming analysis agrees with Praat on the dev corpus (running peak)", "[analysis][praat]") {
  check_corpus([](const jali::test::TestAudio&) { return 0.0; }, "streaming (running peak)");
}

// Offline, two passes: the first finds the sound's peak, the second uses it as Praat does.
TEST_CASE("two-pass analysis with the whole sound's peak agrees with Praat", "[analysis][praat]") {
  check_corpus(
      [](const jali::test::TestAudio& a) {
        jali::AnalysisSummary s;
        analyse(a, 0.0, &s);
        return s.pitch_peak;
      },
      "offline (global peak, 2 passes)");
}
