// `jali live --phonemes-from osc`: phoneme events sent with liblo's oscsend to --listen reach the
// live stream (JACK dummy server as the capture device): the exit line counts them, and the
// MBP viseme rises around the M that was sent; the threads line reports the --cpu-latency request.
#include <catch2/catch.hpp>

#include <chrono>
#include <sstream>
#include <thread>

#include "support/net_test_support.h"
#include "support/jack_server.h"
#include "tools/cli_support.h"

namespace {

bool has_ports(const std::string& client) {
  return std::system(("jack_lsp 2>/dev/null | grep -q '^" + client + ":'").c_str()) == 0;
}

}  // namespace

TEST_CASE("jali live --phonemes-from osc: oscsend phonemes shape the live frames", "[live][osc][devices_and_ports]") {
  if (jali::test::skip_without_jack()) return;
  const jali::test::ScratchDir scratch("live-osc-ingest");
  const auto& dir = scratch.path();
  const std::string client = "jali-osc-live-" + std::to_string(::getpid());
  // A port free a moment ago, not a fixed one (one in the ephemeral range may be held by any
  // socket bound to port 0, or by another run of the suites).
  const std::string port = std::to_string(jali::test::free_port());
  const auto csv = dir / "live.csv", err = dir / "live.err", rc = dir / "live.rc";
  const std::string live = std::string(JALI_BINARY) + " live --device system --client-name " + client +
                           " --phonemes-from osc --listen 127.0.0.1:" + port + " --seconds 5 --cpu-latency 0 --csv '" +
                           csv.string() + "'";
  REQUIRE(std::system(("( timeout 60 " + live + " 2>'" + err.string() + "'; echo $? > '" + rc.string() + "' ) &").c_str()) == 0);
  for (int i = 0; i < 100 && !has_ports(client); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  INFO(jali::test::read_file(err));
  REQUIRE(has_ports(client));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  // Media time of the stream is ~0.5 s now: these are ahead of the audio, as an aligner's are
  // not, but as a TTS engine's are.
  REQUIRE(std::system(("oscsend 127.0.0.1 " + port + " /jali/phoneme isffiii 0 M 2.5 2.6 0 0 1").c_str()) == 0);
  REQUIRE(std::system(("oscsend 127.0.0.1 " + port + " /jali/phoneme isffiii 0 AA1 2.6 2.9 1 0 2").c_str()) == 0);
  for (int i = 0; i < 300 && !std::filesystem::exists(rc); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  REQUIRE(std::filesystem::exists(rc));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::string log = jali::test::read_file(err);
  std::printf("\n%s", log.c_str());
  CHECK(std::stoi(jali::test::read_file(rc)) == 0);
  CHECK(log.find("phonemes from OSC ingest on 127.0.0.1:" + port) != std::string::npos);
  CHECK(log.find("osc ingest: 2 packets, 2 phonemes, 0 dropped") != std::string::npos);
  // The worker's scheduling is reported: SCHED_FIFO 50 by default, or why it was refused.
  CHECK((log.find("jali live: threads: SCHED_FIFO 50 (workers), 49 (sinks)") != std::string::npos ||
         log.find("jali live: threads: normal (SCHED_FIFO 50: ") != std::string::npos));
  // --cpu-latency 0: the CPU latency QoS request is held (as root) or refused with the reason.
  CHECK((log.find("; CPU latency QoS 0 us (idle CPUs poll)") != std::string::npos ||
         log.find("; CPU latency QoS 0 us not granted (") != std::string::npos));

  // MBP (column 4 + index 18 of the 21 visemes) peaks inside 2.4..2.7 s.
  std::istringstream in(jali::test::read_file(csv));
  std::string line;
  std::getline(in, line);
  double peak = 0, peak_t = -1;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() >= 4 + 21 && v[4 + 18] > peak) {
      peak = v[4 + 18];
      peak_t = v[0];
    }
  }
  std::printf("MBP peak %.2f at %.3f s\n", peak, peak_t);
  CHECK(peak > 0.3);
  CHECK(peak_t >= 2.4);
  CHECK(peak_t <= 2.7);
  std::filesystem::remove_all(dir);
}
