// `jali live` until Ctrl-C, as a VTuber runs it (JACK dummy server as the capture device,
// --phonemes-from none, frames to a receiver in the test over OSC): SIGINT ends it with exit
// code 130 (as `jali stream`), its CSV committed; on the way, /jali/announce states its --fps and
// --latency, and every frame reaches the receiver at least L after its time tag (the tag is when
// its sound was captured: docs/protocol.md, "Time tags").
#include <catch2/catch.hpp>

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "support/child_process.h"
#include "support/jack_server.h"
#include "tools/cli_support.h"
#include "tools/osc_receiver.h"

using namespace std::chrono_literals;

TEST_CASE("jali live: Ctrl-C ends it with exit code 130, announce and time tags as configured",
          "[live][osc][sigint][devices_and_ports]") {
  if (jali::test::skip_without_jack()) return;
  const jali::test::ScratchDir scratch("live-sigint");
  const auto& dir = scratch.path();
  const auto csv = dir / "live.csv", err = dir / "live.err";
  jali::test::OscReceiver receiver;
  const double latency_ms = 60.0;
  jali::test::Child live({JALI_BINARY, "live", "--device", "system", "--client-name", "jali-sigint-" + std::to_string(::getpid()),
                    "--phonemes-from", "none", "--fps", "30", "--latency", "60", "--osc", receiver.endpoint(),
                              "--csv", csv.string()},
                             err.string());
  REQUIRE(live.started());
  // Frames flow: 30 of them is a second of capture.
  const bool flowing = receiver.wait_for("/jali/frame", 30, 20000ms);
  INFO(jali::test::read_file(err));
  REQUIRE(flowing);
  const auto before = receiver.messages();  // all released by audio up to t_k + L
  live.signal(SIGINT);
  const int code = live.wait(10000ms);
  const std::string log = jali::test::read_file(err);
  INFO(log);
  CHECK(code == 130);
  CHECK(log.find("jali live: exit: stream 0:") != std::string::npos);
  // The CSV is committed, nothing left staged beside it.
  CHECK(std::filesystem::exists(csv));
  CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}) == 2);

  const auto announcements = receiver.messages("/jali/announce");
  REQUIRE_FALSE(announcements.empty());
  for (const auto& a : announcements) {
    REQUIRE(a.numbers.size() == 4);
    CHECK(a.numbers[2] == 30.0);        // fps
    CHECK(a.numbers[3] == latency_ms);  // look-ahead
  }
  double min_lag_ms = 1e9;
  std::size_t frames = 0;
  for (const auto& m : before) {
    if (m.address != "/jali/frame") continue;
    ++frames;
    min_lag_ms = std::min(min_lag_ms, static_cast<double>(m.arrival_unix_ns - m.tag_unix_ns) * 1e-6);
  }
  std::printf("jali live (JACK dummy, L %.0f ms): %zu frames before SIGINT, arrival - tag >= %.2f ms\n", latency_ms,
              frames, min_lag_ms);
  CHECK(frames >= 30);
  CHECK(min_lag_ms >= latency_ms - 1.0);
  std::filesystem::remove_all(dir);
}
