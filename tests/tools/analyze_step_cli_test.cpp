// `jali analyze --step` outside 0.001..0.05 s is refused by the option itself, as every range
// option is (CLI11's message naming the option and the range), not later with the audio file's
// name and an internal structure's (FeatureConfig.step).
#include <catch2/catch.hpp>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::run_jali;

TEST_CASE("analyze --step out of range: the option and its range in one line", "[analyze][errors]") {
  for (const char* step : {"0.5", "0", "-0.01", "0.0009"}) {
    const auto r = run_jali("analyze " + corpus("espeak_bilabial.wav") + " --step " + step);
    INFO("--step " << step << "\nstderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(r.out.empty());
    CHECK(r.err.find("--step") != std::string::npos);
    CHECK(r.err.find("not in range 0.001000 to 0.050000") != std::string::npos);  // CLI11's wording
    CHECK(r.err.find("espeak_bilabial.wav") == std::string::npos);
    CHECK(r.err.find("FeatureConfig") == std::string::npos);
  }
  for (const char* step : {"0.001", "0.05"}) {
    const auto ok = run_jali("analyze " + corpus("espeak_bilabial.wav") + " --step " + step);
    INFO(ok.err);
    CHECK(ok.exit_code == 0);
  }
}
