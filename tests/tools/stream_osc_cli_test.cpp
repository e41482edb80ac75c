// `jali stream --osc`: frames published over UDP reach real receivers — our own `jali dump`
// (sequence numbers: loss, jitter) and liblo's `oscdump` (third party: one Apply per frame).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <thread>

#include "support/child_process.h"
#include "support/net_test_support.h"
#include "net/osc_writer.h"
#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::run_jali;
namespace nt = jali::test;
using namespace std::chrono_literals;

namespace {

// Sends /<name> to oscdump on `port` (every 10 ms, until oscdump has printed it, 5 s at most).
// Loopback datagrams to one socket arrive in the order sent, so once a marker sent after the
// sender exited is printed, so is everything the sender sent.
bool oscdump_printed_marker(nt::Child& dump, std::uint16_t port, const std::string& name) {
  auto s = jali::net::UdpSocket::for_sending(AF_INET);
  std::array<std::byte, 64> buf{};
  jali::net::OscWriter w(buf);
  w.begin_message("/" + name, "");
  w.end_message();
  const auto to = jali::net::parse_endpoint("127.0.0.1:" + std::to_string(port));
  return nt::eventually([&] {
    s.send_to(w.packet(), to);
    return dump.output().find("/" + name) != std::string::npos;
  });
}

}  // namespace

TEST_CASE("jali stream --realtime --osc to jali dump: every frame arrives, none lost", "[stream][osc][devices_and_ports]") {
  const jali::test::ScratchDir scratch("stream-osc");
  const auto& dir = scratch.path();
  // A port free a moment ago, not a fixed one: one in the ephemeral range may be anybody's
  // (another run of the suites, a socket bound to port 0), and then the dump could not bind.
  const std::string port = std::to_string(nt::free_port());
  // The dump reports when it has all 111 frames (the stream says it published exactly 111, so
  // no more can come), not after a fixed time the stream has to fit in; 20 s if some never come.
  nt::Child dump({JALI_BINARY, "dump", "--port", port, "--count", "111", "--seconds", "20", "--quiet", "--json"},
                 (dir / "dump.out").string());
  REQUIRE(dump.started());
  // jali dump says where it listens (stderr, in the same file) once its socket is bound.
  REQUIRE(nt::eventually([&] { return dump.output().find("listening on") != std::string::npos; }));
  const std::string base = corpus("espeak_bilabial");
  const auto r = run_jali("stream " + base + ".wav --phonemes " + base +
                          ".TextGrid --latency 40 --realtime --cpu-latency 0 --osc 127.0.0.1:" + port + " --profile native");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("111 frames published, 0 dropped") != std::string::npos);
  // The CPU latency QoS request is held (as root) or refused with the reason, and said so.
  CHECK((r.err.find("; CPU latency QoS 0 us (idle CPUs poll)") != std::string::npos ||
         r.err.find("; CPU latency QoS 0 us not granted (") != std::string::npos));
  const int dump_exit = dump.wait(25000ms);
  INFO(dump.output());
  REQUIRE(dump_exit == 0);
  const auto lines = nt::lines_of(dump.output());
  REQUIRE_FALSE(lines.empty());
  const auto doc = nlohmann::json::parse(lines.back());
  std::printf("jali dump of jali stream --realtime: %s\n", doc.dump().c_str());
  CHECK(doc.at("frames").get<int>() == 111);  // ceil(1.849 s * 60 fps)
  CHECK(doc.at("lost").get<int>() == 0);
  CHECK(doc.at("malformed").get<int>() == 0);
  CHECK(doc.at("jitter_p99_ms").get<double>() >= 0.0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream --osc --profile vmc to liblo's oscdump: one Apply per frame", "[stream][osc][devices_and_ports]") {
  const jali::test::ScratchDir scratch("stream-vmc");
  const auto& dir = scratch.path();
  const std::uint16_t port = nt::free_port();  // not a fixed port (see the test above)
  // Line-buffered (-L): what it received is in the file as soon as it is printed. It runs until
  // the test has read it, not for a fixed time the stream has to fit in.
  nt::Child dump({"oscdump", "-L", std::to_string(port)}, (dir / "oscdump.txt").string());
  REQUIRE(dump.started());
  REQUIRE(oscdump_printed_marker(dump, port, "ready"));
  const std::string base = corpus("espeak_bilabial");
  const auto r = run_jali("stream " + base + ".wav --phonemes " + base +
                          ".TextGrid --latency 40 --realtime --osc 127.0.0.1:" + std::to_string(port) + " --profile vmc");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // The stream has exited: once a marker sent now is printed, everything it sent is too.
  REQUIRE(oscdump_printed_marker(dump, port, "done"));
  const std::string text = dump.output();
  dump.terminate();
  std::size_t applies = 0, values = 0;
  for (std::size_t at = 0; (at = text.find("/VMC/Ext/Blend/Apply", at)) != std::string::npos; ++at) ++applies;
  for (std::size_t at = 0; (at = text.find("/VMC/Ext/Blend/Val sf", at)) != std::string::npos; ++at) ++values;
  CHECK(applies == 111);
  CHECK(values == 111 * 5);  // VRM 0.x presets A I U E O
  std::filesystem::remove_all(dir);
}
