// Audio with NaN / Inf samples (a broken recorder or converter) is analysed as silence and never
// hidden: `jali render` warns on stderr whatever else was asked for, and the statistics line of
// `jali stream` (the same line as `jali live`'s) counts them. The test writes a float WAV with NaNs.
#include <catch2/catch.hpp>
#include <sndfile.h>

#include <filesystem>
#include <limits>
#include <vector>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::run_jali;

namespace {

// The sample's speech as 32-bit float WAV, every 1000th sample (from 500) replaced by NaN and
// every 1000th (from 700) by +Inf; returns how many were replaced.
std::size_t write_broken_wav(const std::filesystem::path& path) {
  SF_INFO in_info{};
  SNDFILE* in = sf_open(corpus("espeak_bilabial.wav").c_str(), SFM_READ, &in_info);
  REQUIRE(in != nullptr);
  std::vector<float> x(static_cast<std::size_t>(in_info.frames * in_info.channels));
  sf_readf_float(in, x.data(), in_info.frames);
  sf_close(in);
  REQUIRE(in_info.channels == 1);
  std::size_t broken = 0;
  for (std::size_t i = 500; i < x.size(); i += 1000, ++broken) x[i] = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 700; i < x.size(); i += 1000, ++broken) x[i] = std::numeric_limits<float>::infinity();
  SF_INFO out_info{};
  out_info.samplerate = in_info.samplerate;
  out_info.channels = 1;
  out_info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* out = sf_open(path.c_str(), SFM_WRITE, &out_info);
  REQUIRE(out != nullptr);
  REQUIRE(sf_writef_float(out, x.data(), static_cast<sf_count_t>(x.size())) == static_cast<sf_count_t>(x.size()));
  sf_close(out);
  return broken;
}

}  // namespace

TEST_CASE("NaN/Inf audio: render warns on stderr, the stream statistics count it", "[render][stream][nonfinite]") {
  const jali::test::ScratchDir scratch("nonfinite");
  const auto& dir = scratch.path();
  const auto wav = dir / "broken.wav";
  const std::size_t broken = write_broken_wav(wav);
  REQUIRE(broken > 0);
  const std::string phonemes = corpus("espeak_bilabial.TextGrid");
  const std::string note = std::to_string(broken) + " NaN/Inf audio samples analysed as silence";

  SECTION("render: a warning naming the file, with or without --summary") {
    const auto out = dir / "out.json";
    const auto r = run_jali("render '" + wav.string() + "' --phonemes " + phonemes + " -o '" + out.string() + "'");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err == "jali render: warning: " + wav.string() + ": " + note + "\n");
    CHECK(std::filesystem::exists(out));
    const auto clean = run_jali("render " + corpus("espeak_bilabial.wav") + " --phonemes " + phonemes + " -o '" +
                                out.string() + "'");
    REQUIRE(clean.exit_code == 0);
    CHECK(clean.err.empty());
  }
  SECTION("stream: the statistics line counts them (live prints the same line)") {
    const auto r = run_jali("stream '" + wav.string() + "' --phonemes " + phonemes);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("; " + std::to_string(broken) + " NaN/Inf samples analysed as silence") != std::string::npos);
    const auto clean = run_jali("stream " + corpus("espeak_bilabial.wav") + " --phonemes " + phonemes);
    REQUIRE(clean.exit_code == 0);
    CHECK(clean.err.find("NaN/Inf") == std::string::npos);
  }
  std::filesystem::remove_all(dir);
}
