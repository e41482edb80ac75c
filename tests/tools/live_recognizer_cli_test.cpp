// `jali live` with its default phoneme source, the recognizer, through the JACK dummy server
// (tools/scripts/jack-dummy.sh): a corpus recording is played (AudioPlayback, PortAudio's JACK
// host API) into the capture ports of a running `jali live`, connected with jack_connect; the
// live recognizer must turn it into phonemes (events in its exit line, non-neutral frames in the
// CSV) and the frames must reach a UDP receiver (`jali dump`) through --osc.
// Without a capture device it fails with one clear line naming the devices.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <regex>
#include <sstream>
#include <thread>

#include "support/child_process.h"
#include "support/net_test_support.h"
#include "runtime/formats/audio_file.h"
#include "runtime/audio/audio_playback.h"
#include "analysis/resampler.h"
#include "support/jack_server.h"
#include "tools/cli_support.h"

using jali::test::run_jali;
namespace nt = jali::test;
using namespace std::chrono_literals;

using jali::test::shell_output;

namespace {

// JACK port names of `client` (one per line of jack_lsp).
std::vector<std::string> ports_of(const std::string& client) {
  std::vector<std::string> ports;
  std::istringstream in(shell_output("jack_lsp 2>/dev/null"));
  for (std::string line; std::getline(in, line);)
    if (line.rfind(client + ":", 0) == 0) ports.push_back(line);
  return ports;
}

std::size_t moving_frames(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int i = 0; i < 4; ++i) std::getline(row, cell, ',');
    float best = 0;
    while (std::getline(row, cell, ',')) best = std::max(best, std::stof(cell));
    n += best > 0.25f;
  }
  return n;
}

}  // namespace

TEST_CASE("jali live: recognized phonemes from speech played into JACK, frames out over --osc",
          "[live][recognizer][jack][devices_and_ports]") {
  if (jali::test::skip_without_jack()) return;
  const jali::test::ScratchDir scratch("live-recognizer");
  const auto& dir = scratch.path();
  const std::string live_client = "jali-rec-live-" + std::to_string(::getpid());
  const std::string player_client = "jali-rec-player-" + std::to_string(::getpid());
  // A port free a moment ago, not a fixed one: a port in the ephemeral range may be held by
  // anybody (another run of the suites, any socket bound to port 0), and the dump then fails.
  const std::string port = std::to_string(nt::free_port());
  const auto csv = dir / "live.csv", err = dir / "live.err", rc = dir / "live.rc";
  // The dump must outlive jali live (9 s plus its start-up): it reports after 16 s. Its output
  // and errors go to a file (stderr included), so a dump that could not listen says why.
  nt::Child dump({JALI_BINARY, "dump", "--port", port, "--seconds", "16", "--quiet", "--json"},
                 (dir / "dump.out").string());
  REQUIRE(dump.started());
  // The receiver binds first: jali dump says where it listens once its socket is bound.
  REQUIRE(nt::eventually([&] { return dump.output().find("listening on") != std::string::npos; }));
  const std::string live = std::string(JALI_BINARY) + " live --device system --client-name " + live_client +
                           " --seconds 9 --csv '" + csv.string() + "' --osc 127.0.0.1:" + port +
                           " --profile native";
  REQUIRE(std::system(("( timeout 60 " + live + " 2>'" + err.string() + "'; echo $? > '" + rc.string() + "' ) &").c_str()) == 0);

  // Wait for its capture ports, then play the recording into them.
  std::vector<std::string> in_ports;
  for (int i = 0; i < 100 && in_ports.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    in_ports = ports_of(live_client);
  }
  INFO(jali::test::read_file(err));
  REQUIRE(in_ports.size() == 2);

  const jali::AudioClip clip = jali::read_audio_file(jali::test::corpus("flite_slt_fricative.wav"));
  jali::PlaybackConfig pc;
  pc.device = "system";
  pc.client_name = player_client;
  jali::AudioPlayback player(pc);
  REQUIRE(player.sample_rate() == 48000);
  const std::vector<float> audio = jali::resample_clip(clip.samples, clip.sample_rate, player.sample_rate());
  player.start();
  const auto out_ports = ports_of(player_client);
  REQUIRE(out_ports.size() >= 1);
  for (std::size_t i = 0; i < in_ports.size(); ++i)
    REQUIRE(std::system(("jack_connect '" + out_ports[std::min(i, out_ports.size() - 1)] + "' '" + in_ports[i] + "'").c_str()) == 0);
  std::size_t queued = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (queued < audio.size() && std::chrono::steady_clock::now() < deadline) {
    queued += player.try_queue(std::span<const float>(audio).subspan(queued));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  while (player.consumed() < audio.size() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  CHECK(player.consumed() >= audio.size());

  // jali live ends after --seconds; the dump after its own --seconds.
  for (int i = 0; i < 300 && !std::filesystem::exists(rc); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  player.stop();
  REQUIRE(std::filesystem::exists(rc));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::string log = jali::test::read_file(err);
  std::printf("\n%s", log.c_str());
  CHECK(std::stoi(jali::test::read_file(rc)) == 0);
  std::smatch m;
  REQUIRE(std::regex_search(log, m, std::regex(R"(jali live: recognizer: (\d+) events, lag p50 (\d+) ms)")));
  // Silence alone gives 2-3 pause events; the 21 phones of the recording give far more.
  CHECK(std::stoi(m[1]) >= 10);
  const std::size_t moving = moving_frames(jali::test::read_file(csv));
  std::printf("jali live: %zu frames with a viseme above 0.25\n", moving);
  CHECK(moving >= 20);

  // The dump's report comes when it exits, after its 16 s.
  const int dump_exit = dump.wait(30000ms);
  INFO(dump.output());
  REQUIRE(dump_exit == 0);
  const auto dump_lines = nt::lines_of(dump.output());
  REQUIRE_FALSE(dump_lines.empty());
  const auto doc = nlohmann::json::parse(dump_lines.back());
  std::printf("jali dump of jali live --osc: %s\n", doc.dump().c_str());
  std::smatch pub;
  REQUIRE(std::regex_search(log, pub, std::regex(R"(osc: (\d+) frames published)")));
  CHECK(std::stoi(pub[1]) > 400);  // 9 s at 60 fps, less start-up
  CHECK(doc.at("frames").get<int>() == std::stoi(pub[1]));
  CHECK(doc.at("lost").get<int>() == 0);
  CHECK(doc.at("malformed").get<int>() == 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali live with the default (recognizer) source and no such device: one clear line",
          "[live][recognizer][devices_and_ports]") {
  const auto r = run_jali("live --device no-such-microphone-xyz");
  CHECK(r.exit_code == 2);
  CHECK(r.err.rfind("jali live: error:", 0) == 0);
  CHECK(r.err.find("no-such-microphone-xyz") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one line, nothing from the model load
}
