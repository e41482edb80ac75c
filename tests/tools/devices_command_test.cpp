// `jali devices` end to end: the built CLI lists both backends, in text and JSON, and refuses
// an unknown backend with a non-zero exit code.
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <string>

#include "support/jack_server.h"

namespace {

struct Run {
  int status = -1;
  std::string out;
};

Run run(const std::string& args) {
  Run r;
  const std::string cmd = std::string(JALI_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) r.out += buf.data();
  r.status = pclose(p);
  return r;
}

}  // namespace

TEST_CASE("jali devices prints both backends", "[audio][devices][cli][devices_and_ports][tsan]") {
  const Run r = run("devices");
  INFO(r.out);
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::StartsWith("portaudio:\n"));
  CHECK_THAT(r.out, Catch::Contains("\nrtaudio:\n"));
  CHECK_THAT(r.out, !Catch::Contains("ALSA lib"));  // the libraries' chatter is kept out
  if (jali::test::jack_server_running()) {
    CHECK_THAT(r.out, Catch::Contains("[0] system (JACK Audio Connection Kit) - 2 in, 2 out, 48000 Hz"));
    CHECK_THAT(r.out, Catch::Contains("system (jack) - 2 in, 2 out, 48000 Hz"));
  }
}

TEST_CASE("jali devices --json lists devices per backend", "[audio][devices][cli][devices_and_ports][tsan]") {
  const Run r = run("devices --json --backend rtaudio");
  INFO(r.out);
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("\"backend\": \"rtaudio\""));
  CHECK_THAT(r.out, Catch::Contains("\"devices\": ["));
  CHECK_THAT(r.out, !Catch::Contains("\"backend\": \"portaudio\""));
  if (jali::test::jack_server_running()) CHECK_THAT(r.out, Catch::Contains("\"input_channels\": 2"));
}

TEST_CASE("jali devices refuses an unknown backend", "[audio][devices][cli][devices_and_ports][tsan]") {
  const Run r = run("devices --backend jack");
  CHECK(r.status != 0);
  CHECK_THAT(r.out, Catch::Contains("portaudio"));
}
