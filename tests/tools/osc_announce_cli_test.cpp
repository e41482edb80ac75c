// The native profile's /jali/announce states the sender's frame rate and look-ahead
// (docs/protocol.md): `jali stream --fps 30 --latency 40 --osc` must announce 30 fps and 40 ms,
// not the encoder's defaults (60 fps, 0 ms). `jali live` takes the same path (tools/sink_options).
#include <catch2/catch.hpp>

#include "tools/cli_support.h"
#include "tools/osc_receiver.h"

using jali::test::corpus;
using jali::test::run_jali;

TEST_CASE("jali stream --osc announces the stream's --fps and --latency",
          "[stream][osc][announce][devices_and_ports]") {
  jali::test::OscReceiver receiver;
  const std::string base = corpus("espeak_bilabial");
  const auto r = run_jali("stream " + base + ".wav --phonemes " + base +
                          ".TextGrid --fps 30 --latency 40 --osc " + receiver.endpoint());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // 1.849 s at 30 fps: 56 frames, announced before the first and then every 60 frames.
  REQUIRE(r.err.find("56 frames published, 0 dropped") != std::string::npos);
  REQUIRE(receiver.wait_for("/jali/frame", 56));
  const auto announcements = receiver.messages("/jali/announce");
  REQUIRE(announcements.size() == 1);
  const auto& a = announcements.front();
  CHECK(a.types == "isiff");
  REQUIRE(a.numbers.size() == 4);  // version, visemes, fps, latency
  CHECK(a.numbers[0] == 1);
  CHECK(a.numbers[1] == 21);
  CHECK(a.numbers[2] == 30.0);
  CHECK(a.numbers[3] == 40.0);
  CHECK(receiver.malformed() == 0);
}
