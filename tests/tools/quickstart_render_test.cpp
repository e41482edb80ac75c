// The quick start's last step (tools/scripts/quickstart.sh): the offline render of the sample
// with its summary and constraint audit, as the README says it prints. Runs the script's line.
#include <catch2/catch.hpp>

#include <regex>
#include <string>

#include "tools/cli_support.h"

using namespace jali::test;

TEST_CASE("quick start: the offline render prints its summary and the constraint audit", "[quickstart][audit]") {
  const std::string script = read_file(jali::test::source_file("tools/scripts/quickstart.sh"));
  REQUIRE(script.find("render \"$sample.wav\" --phonemes \"$sample.TextGrid\" --summary --audit") != std::string::npos);
  const std::string readme = read_file(jali::test::source_file("README.md"));
  CHECK(readme.find("the constraint audit") != std::string::npos);

  const std::string sample = corpus("espeak_bilabial");
  const CommandResult r = run_jali("render " + sample + ".wav --phonemes " + sample + ".TextGrid --summary --audit");
  INFO(r.err << r.out);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out.find("model      19 articulations") != std::string::npos);
  // "Bob bought my mom a pumpkin pie.": every bilabial closes the lips; no f/v or s/z to check.
  CHECK(std::regex_search(r.out, std::regex(R"(audit +constraint 1: bilabials close the lips +10 / 10 +100\.0 %)")));
  CHECK(std::regex_search(r.out, std::regex(R"(audit +constraint 2: labiodentals lip to teeth +0 / 0 +n/a)")));
  CHECK(std::regex_search(r.out, std::regex(R"(audit +constraint 3: sibilants narrow the jaw +0 / 0 +n/a)")));
  CHECK(r.out.find("miss") == std::string::npos);
}
