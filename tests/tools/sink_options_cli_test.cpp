// --profile and --map belong to an --osc destination: given without any, `jali stream`,
// `jali live` and `jali say` refuse them at once (they would silently do nothing), and so does
// net::destinations_from_options for a program that calls it itself.
#include <catch2/catch.hpp>

#include "net/destinations.h"
#include "coarticulation/vocabulary/input_error.h"
#include "tools/cli_support.h"
#include "tools/osc_receiver.h"

using jali::test::corpus;
using jali::test::run_jali;

TEST_CASE("sink options: --profile or --map without --osc is an error, not ignored",
          "[osc][profile][errors][devices_and_ports]") {
  const std::string base = corpus("espeak_bilabial");
  const std::string stream = "stream " + base + ".wav --phonemes " + base + ".TextGrid ";
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {stream + "--profile vmc", "--profile requires --osc"},
      {stream + "--map " + base + ".TextGrid", "--map requires --osc"},
      {"live --profile arkit --phonemes-from none", "--profile requires --osc"},
      {"say hi --no-play --profile arkit", "--profile requires --osc"},
      {"say hi --no-play --map x.map", "--map requires --osc"},
  };
  for (const Case& c : cases) {
    const auto r = run_jali(c.args);
    INFO(c.args << "\nstderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(r.err.find(c.says) != std::string::npos);
  }
  // With --osc both are fine (the profile applies to the destination).
  jali::test::OscReceiver receiver;
  const auto ok = run_jali(stream + "--osc " + receiver.endpoint() + " --profile vmc");
  INFO(ok.err);
  CHECK(ok.exit_code == 0);

  using jali::net::destinations_from_options;
  CHECK_THROWS_WITH(destinations_from_options({}, {"vmc"}, {}),
                    "--profile 'vmc' given without --osc: each applies to the --osc HOST:PORT destination in the "
                    "same place");
  CHECK_THROWS_AS(destinations_from_options({}, {}, {"my.map"}), jali::InputError);
  CHECK(destinations_from_options({}, {}, {}).empty());
}
