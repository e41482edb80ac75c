// `jali devices` end to end: the built CLI lists both backends, in text and JSON, and refuses
// an unknown backend with a non-zero exit code.
#include <catch2/catch.hpp>

#include <string>

#include "support/jack_server.h"
#include "support/jali_command.h"

namespace {

// `jali <args>` with stderr in the same output, as a user sees it on a terminal.
jali::test::CommandResult run(const std::string& args) {
  return jali::test::run_jali(args, jali::test::Stderr::WithStdout);
}

}  // namespace

TEST_CASE("jali devices prints both backends", "[audio][devices][cli][devices_and_ports][tsan]") {
  const auto r = run("devices");
  INFO(r.out);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("portaudio:\n"));
  CHECK_THAT(r.out, Catch::Contains("\nrtaudio:\n"));
  CHECK_THAT(r.out, !Catch::Contains("ALSA lib"));  // the libraries' chatter is kept out
  if (jali::test::jack_server_running()) {
    CHECK_THAT(r.out, Catch::Contains("[0] system (JACK Audio Connection Kit) - 2 in, 2 out, 48000 Hz"));
    CHECK_THAT(r.out, Catch::Contains("system (jack) - 2 in, 2 out, 48000 Hz"));
  }
}

TEST_CASE("jali devices --json lists devices per backend", "[audio][devices][cli][devices_and_ports][tsan]") {
  const auto r = run("devices --json --backend rtaudio");
  INFO(r.out);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"backend\": \"rtaudio\""));
  CHECK_THAT(r.out, Catch::Contains("\"devices\": ["));
  CHECK_THAT(r.out, !Catch::Contains("\"backend\": \"portaudio\""));
  if (jali::test::jack_server_running()) CHECK_THAT(r.out, Catch::Contains("\"input_channels\": 2"));
}

TEST_CASE("jali devices refuses an unknown backend", "[audio][devices][cli][devices_and_ports][tsan]") {
  const auto r = run("devices --backend jack");
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.out, Catch::Contains("portaudio"));
}
