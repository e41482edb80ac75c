// `jali dump` against a publisher on loopback: a generated stream at a steady frame rate
// arrives with 0 loss, and the report gives the rate, p99 jitter and latency.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "runtime/sinks/publisher.h"
#include "runtime/rt/wall_clock.h"
#include "support/child_process.h"
#include "support/files.h"
#include "support/net_test_support.h"

using namespace jali;
using namespace jali::net;
using namespace jali::sinks;
using namespace std::chrono_literals;

namespace {

// Publishes `frames` frames at `fps`, each submitted at its own presentation time (as an engine
// would with L = 0), to `port` with `profile`.
PublisherStats publish(std::uint16_t port, const std::string& profile, int frames, double fps) {
  PublisherConfig cfg;
  DestinationConfig d;
  d.endpoint = parse_endpoint("127.0.0.1:" + std::to_string(port));
  d.encoder.profile = find_profile(profile);
  d.encoder.fps = static_cast<float>(fps);
  cfg.destinations.push_back(std::move(d));
  Publisher pub(cfg);
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / fps));
  const auto start = std::chrono::steady_clock::now() + 20ms;
  for (int k = 0; k < frames; ++k) {
    const auto at = start + k * period;
    std::this_thread::sleep_until(at);
    Frame f = test::make_frame(static_cast<std::uint64_t>(k), 0, fps);
    f.emit_ns = rt::steady_now_ns();
    pub.submit(f, std::chrono::duration_cast<std::chrono::nanoseconds>(at.time_since_epoch()).count());
  }
  pub.stop();
  return pub.stats();
}

nlohmann::json run_dump(const std::string& profile, int frames, double fps) {
  const std::uint16_t port = test::free_port();
  test::Child dump({JALI_BINARY, "dump", "--port", std::to_string(port), "--count", std::to_string(frames),
                    "--seconds", "20", "--json", "--quiet"});
  REQUIRE(dump.started());
  // jali dump says where it listens on stderr once its socket is bound.
  REQUIRE(test::eventually([&] { return dump.output().find("listening on") != std::string::npos; }));
  const auto st = publish(port, profile, frames, fps);
  CHECK(st.frames_dropped == 0);
  CHECK(st.datagrams_dropped == 0);
  REQUIRE(dump.wait(20000ms) == 0);
  const auto lines = test::lines_of(dump.output());
  REQUIRE_FALSE(lines.empty());
  INFO(dump.output());
  return nlohmann::json::parse(lines.back());
}

}  // namespace

TEST_CASE("jali dump: native stream on loopback shows 0 loss and reports p99 jitter", "[dump][devices_and_ports][tsan]") {
  constexpr int kFrames = 120;
  const auto r = run_dump("native", kFrames, 100.0);
  CHECK(r["frames"] == kFrames);
  CHECK(r["malformed"] == 0);
  CHECK(r["lost"] == 0);
  CHECK(r["reordered"] == 0);
  CHECK(r["sequenced"].get<int>() >= kFrames + 1);  // frames + announcements
  CHECK(r["announcements"].get<int>() >= 2);        // first frame and every 60 frames
  CHECK(r["rate_fps"].get<double>() == Approx(100.0).epsilon(0.1));
  REQUIRE(r["jitter_p99_ms"].is_number());
  CHECK(r["jitter_p99_ms"].get<double>() >= 0.0);
  CHECK(r["jitter_p99_ms"].get<double>() < 50.0);  // a sanity bound, not a performance claim
  REQUIRE(r["latency_p50_ms"].is_number());
  // Frames were sent at their presentation time: arrival is within tens of ms of the time tag.
  CHECK(std::abs(r["latency_p50_ms"].get<double>()) < 50.0);
}

TEST_CASE("jali dump: a vmc stream is counted by its Apply messages", "[dump][devices_and_ports][tsan]") {
  constexpr int kFrames = 50;
  const auto r = run_dump("vmc", kFrames, 100.0);
  CHECK(r["frames"] == kFrames);
  CHECK(r["malformed"] == 0);
  CHECK(r["sequenced"] == 0);  // VMC carries no sequence numbers by default
  REQUIRE(r["jitter_p99_ms"].is_number());
}

TEST_CASE("jali dump prints every frame of the native profile with its fields", "[dump][devices_and_ports][tsan]") {
  const std::uint16_t port = test::free_port();
  test::Child dump({JALI_BINARY, "dump", "--port", std::to_string(port), "--count", "3", "--seconds", "20"});
  REQUIRE(test::eventually([&] { return dump.output().find("listening on") != std::string::npos; }));
  publish(port, "native", 3, 100.0);
  REQUIRE(dump.wait(20000ms) == 0);
  const std::string out = dump.output();
  INFO(out);
  const Frame f = test::make_frame(2, 0, 100.0);
  char expect[128];
  std::snprintf(expect, sizeof expect, "frame 2 stream 0 t=%.6f ja=%.4f li=%.4f jaw=%.4f Ah=%.4f", f.t.seconds,
                f.ja, f.li, f.jaw, f.visemes[0]);
  CHECK(out.find(expect) != std::string::npos);
  CHECK(out.find("loss: 0 datagrams lost of 4 expected") != std::string::npos);
  CHECK(out.find("jitter: p50 ") != std::string::npos);
}
