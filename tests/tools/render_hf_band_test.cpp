// `jali render` states the high-frequency band its JA/LI analysis measured (docs/analysis.md:
// 8-20 kHz, or the highest band the sample rate allows, stated in the output): JSON
// summary.hf_band_hz and the --summary line, the same band `jali analyze` reports.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::run_jali;

namespace {

nlohmann::json render_json(const std::string& name, const std::string& extra = "") {
  const std::string base = corpus(name);
  const auto r = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid " + extra);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE("render states the high-frequency band it used", "[render][hf_band]") {
  // 48 kHz: the whole 8-20 kHz band.
  const auto wide = render_json("human_alsa_front_left");
  CHECK(wide.at("summary").at("hf_band_hz") == nlohmann::json::array({8000.0, 20000.0}));
  // 22050 Hz: Nyquist 11025 Hz, the band clipped to [Nyquist / 2, Nyquist]...
  const auto narrow = render_json("espeak_bilabial");
  CHECK(narrow.at("summary").at("hf_band_hz") == nlohmann::json::array({5512.5, 11025.0}));
  // ...exactly what jali analyze reports for the same file.
  const auto a = run_jali("analyze " + corpus("espeak_bilabial.wav") + " --format json");
  REQUIRE(a.exit_code == 0);
  CHECK(nlohmann::json::parse(a.out).at("hf_band_hz") == narrow.at("summary").at("hf_band_hz"));
  // No band when JA/LI are not measured from the audio.
  CHECK(render_json("espeak_bilabial", "--constant-jali").at("summary").at("hf_band_hz").is_null());

  const std::string base = corpus("espeak_bilabial");
  const auto s = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid --summary");
  REQUIRE(s.exit_code == 0);
  CHECK(s.out.find("hf band    5512.5 - 11025.0 Hz (high-frequency intensity for LI; 8-20 kHz does not fit "
                   "22050 Hz audio: the highest band it allows)") != std::string::npos);
}
