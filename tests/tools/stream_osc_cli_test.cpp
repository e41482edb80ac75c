// `jali stream --osc`: frames published over UDP reach real receivers — our own `jali dump`
// (sequence numbers: loss, jitter) and liblo's `oscdump` (third party: one Apply per frame).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <thread>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::run_jali;

TEST_CASE("jali stream --realtime --osc to jali dump: every frame arrives, none lost", "[stream][osc]") {
  const auto dir = jali::test::temp_dir("stream-osc");
  const auto dump_json = dir / "dump.json";
  const std::string port = "39681";
  const std::string dump = std::string(JALI_BINARY) + " dump --port " + port +
                           " --seconds 5 --quiet --json > '" + dump_json.string() + "' 2>/dev/null &";
  REQUIRE(std::system(dump.c_str()) == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // the receiver binds first
  const std::string base = corpus("espeak_bilabial");
  const auto r = run_jali("stream " + base + ".wav --phonemes " + base +
                          ".TextGrid --latency 40 --realtime --cpu-latency 0 --osc 127.0.0.1:" + port + " --profile native");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("111 frames published, 0 dropped") != std::string::npos);
  // The CPU latency QoS request is held (as root) or refused with the reason, and said so.
  CHECK((r.err.find("; CPU latency QoS 0 us (idle CPUs poll)") != std::string::npos ||
         r.err.find("; CPU latency QoS 0 us not granted (") != std::string::npos));
  std::this_thread::sleep_for(std::chrono::milliseconds(5000));  // dump ends after --seconds
  const auto doc = nlohmann::json::parse(jali::test::slurp(dump_json));
  std::printf("jali dump of jali stream --realtime: %s\n", doc.dump().c_str());
  CHECK(doc.at("frames").get<int>() == 111);  // ceil(1.849 s * 60 fps)
  CHECK(doc.at("lost").get<int>() == 0);
  CHECK(doc.at("malformed").get<int>() == 0);
  CHECK(doc.at("jitter_p99_ms").get<double>() >= 0.0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream --osc --profile vmc to liblo's oscdump: one Apply per frame", "[stream][osc]") {
  const auto dir = jali::test::temp_dir("stream-vmc");
  const auto capture = dir / "oscdump.txt";
  const std::string port = "39682";
  // Line-buffered: `timeout` ends oscdump with SIGTERM, which would lose a block-buffered tail.
  const std::string od = "timeout 6 stdbuf -oL oscdump " + port + " > '" + capture.string() + "' 2>&1 &";
  REQUIRE(std::system(od.c_str()) == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const std::string base = corpus("espeak_bilabial");
  const auto r = run_jali("stream " + base + ".wav --phonemes " + base +
                          ".TextGrid --latency 40 --realtime --osc 127.0.0.1:" + port + " --profile vmc");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(5500));
  const std::string text = jali::test::slurp(capture);
  std::size_t applies = 0, values = 0;
  for (std::size_t at = 0; (at = text.find("/VMC/Ext/Blend/Apply", at)) != std::string::npos; ++at) ++applies;
  for (std::size_t at = 0; (at = text.find("/VMC/Ext/Blend/Val sf", at)) != std::string::npos; ++at) ++values;
  CHECK(applies == 111);
  CHECK(values == 111 * 5);  // VRM 0.x presets A I U E O
  std::filesystem::remove_all(dir);
}
