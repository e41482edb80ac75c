// What `jali live` says about itself and what docs/engine.md says about it name the same
// phoneme sources the code accepts: recognizer, stdin, osc, none.
#include <catch2/catch.hpp>

#include "tools/cli_support.h"

using jali::test::run_jali;
using jali::test::read_file;

TEST_CASE("jali live's help, command summary and docs name every phoneme source", "[live][docs]") {
  const auto help = run_jali("live --help");
  REQUIRE(help.exit_code == 0);
  CHECK(help.out.find("--phonemes-from TEXT:{recognizer,stdin,osc,none}") != std::string::npos);
  CHECK(help.out.find("as JSON lines on stdin, OSC messages, or none") != std::string::npos);
  const auto commands = run_jali("--help");
  CHECK(commands.out.find("live       lip sync from a capture device; phonemes recognized from it, from stdin, over "
                          "OSC, or none") != std::string::npos);
  const std::string engine_md = read_file(jali::test::source_file("docs/engine.md"));
  CHECK(engine_md.find("[--phonemes-from recognizer|stdin|osc|none]") != std::string::npos);
  for (const char* source : {"* `recognizer` (default)", "* `stdin`:", "* `osc`:", "* `none`:"})
    CHECK(engine_md.find(source) != std::string::npos);
}
