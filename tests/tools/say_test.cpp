// `jali say` end to end: espeak-ng speaks through a JACK server (the dummy driver when no real
// one runs: `source tools/scripts/jack-dummy.sh; start_jack_dummy`, or started here), frames go
// to liblo's oscdump, a real OSC receiver. Checks the acceptance: the MBP viseme peaks
// within one frame of the start of each bilabial (espeak-ng's event positions, which
// --phonemes-out writes) and, at --latency 0, rises at least 100 ms before the sound.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/vocabulary/viseme.h"
#include "net/osc_writer.h"
#include "runtime/formats/phoneme_file.h"
#include "support/child_process.h"
#include "support/files.h"
#include "support/jack_server.h"
#include "support/jali_command.h"
#include "support/net_test_support.h"
#include "support/scratch_dir.h"

using namespace jali;
using namespace std::chrono_literals;
namespace nt = jali::test;

namespace {

struct ReceivedFrame {
  long long index = -1;
  double t = 0;
  std::string tag;
  std::array<float, kVisemeCount> visemes{};
};

// oscdump lines: "<tag> /jali/frame ihdfff <stream> <index> <t> <ja> <li> <jaw>" and
// "<tag> /jali/visemes i<f...> <stream> <weights in table order>".
std::vector<ReceivedFrame> parse_frames(const std::string& text) {
  std::vector<ReceivedFrame> frames;
  for (const auto& l : nt::lines_of(text)) {
    std::istringstream in(l);
    std::string tag, address, types;
    if (!(in >> tag >> address >> types)) continue;
    if (address == "/jali/frame") {
      ReceivedFrame f;
      int stream;
      double ja, li, jaw;
      in >> stream >> f.index >> f.t >> ja >> li >> jaw;
      f.tag = tag;
      frames.push_back(f);
    } else if (address == "/jali/visemes" && !frames.empty()) {
      int stream;
      in >> stream;
      for (auto& v : frames.back().visemes) in >> v;
    }
  }
  return frames;
}

double tag_seconds(const std::string& tag) {
  const auto dot = tag.find('.');
  const double sec = static_cast<double>(std::stoull(tag.substr(0, dot), nullptr, 16));
  const double frac = static_cast<double>(std::stoull(tag.substr(dot + 1), nullptr, 16)) / 4294967296.0;
  return sec + frac;
}

}  // namespace

TEST_CASE("say: through JACK to oscdump, MBP at every bilabial, anticipation at --latency 0", "[say][jack][devices_and_ports][tsan]") {
  std::unique_ptr<nt::Child> jackd;
  if (!nt::jack_server_running()) {
    ::setenv("JACK_NO_AUDIO_RESERVATION", "1", 1);
    jackd = std::make_unique<nt::Child>(
        std::vector<std::string>{"jackd", "--no-realtime", "-d", "dummy", "-r", "48000", "-p", "256"});
    REQUIRE(nt::eventually([] { return nt::jack_server_running(); }, 10s));
  }
  const std::uint16_t port = nt::free_port();
  nt::Child dump({"oscdump", "-L", std::to_string(port)});
  REQUIRE(dump.started());
  {  // readiness: oscdump prints a probe
    auto probe = net::UdpSocket::for_sending(AF_INET);
    std::array<std::byte, 32> buf{};
    net::OscWriter w(buf);
    w.begin_message("/probe", "");
    w.end_message();
    const auto to = net::parse_endpoint("127.0.0.1:" + std::to_string(port));
    REQUIRE(nt::eventually([&] {
      probe.send_to(w.packet(), to);
      return dump.output().find("/probe") != std::string::npos;
    }));
  }

  const nt::ScratchDir scratch("say");
  const std::string phonemes = (scratch.path() / "say.phonemes.jsonl").string();
  const std::string csv = (scratch.path() / "say.csv").string();
  const auto t0 = std::chrono::steady_clock::now();
  const auto say = nt::run_jali("say \"Bob bought my mom a pumpkin pie.\" --osc 127.0.0.1:" + std::to_string(port) +
                                    " --latency 0 --backend portaudio --phonemes-out " + phonemes + " --csv " + csv,
                                nt::Stderr::WithStdout);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(say.out);
  REQUIRE(say.exit_code == 0);

  const AlignedSpeech speech = read_phoneme_file(phonemes);
  const double duration = speech.duration.seconds;
  CHECK(duration == Approx(40776.0 / 22050.0).margin(0.01));  // the corpus utterance's length
  CHECK(wall >= duration);                                   // it was played, at real time

  std::vector<ReceivedFrame> frames;
  const auto expected = static_cast<std::size_t>(std::ceil(duration * 60.0));
  nt::eventually([&] {
    frames = parse_frames(dump.output());
    return frames.size() + 1 >= expected;
  });
  std::this_thread::sleep_for(200ms);
  frames = parse_frames(dump.output());
  dump.terminate();
  REQUIRE(frames.size() + 1 >= expected);
  REQUIRE(frames.size() <= expected + 1);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    REQUIRE(frames[k].index == static_cast<long long>(k));
    CHECK(frames[k].t == Approx(k / 60.0).margin(1e-6));
  }
  // Time tags = presentation times on the playback clock: increasing, never faster than the
  // frames' media time, and within the run. (The clock follows the device: a JACK dummy server on
  // a loaded machine plays slower than real time, and the tags stretch with it.)
  for (std::size_t k = 1; k < frames.size(); ++k) CHECK(tag_seconds(frames[k].tag) > tag_seconds(frames[k - 1].tag));
  const double span = tag_seconds(frames.back().tag) - tag_seconds(frames.front().tag);
  CHECK(span >= (frames.size() - 2) / 60.0);
  CHECK(span <= wall);

  const int mbp = static_cast<int>(Viseme::MBP);
  auto w = [&](long k) { return k < 0 || k >= static_cast<long>(frames.size()) ? 0.0f : frames[k].visemes[mbp]; };
  int bilabials = 0, anticipated = 0;
  for (std::size_t i = 0; i < speech.phonemes.size(); ++i) {
    const PhonemeEvent& p = speech.phonemes[i];
    if (!is(p.phoneme, kBilabial)) continue;
    ++bilabials;
    const double s = p.start.seconds;
    const long ks = std::lround(s * 60.0);
    INFO("bilabial " << apple_symbol(p.phoneme) << " at " << s << " s, frame " << ks);
    // A peak (local maximum, plateau included) of MBP within one frame of the bilabial's start.
    bool peak = false;
    for (long k = ks - 1; k <= ks + 1; ++k)
      peak = peak || (w(k) >= 0.5f && w(k) >= w(k - 1) && w(k) >= w(k + 1));
    CHECK(peak);
    // Anticipation: 100 ms (or more) before the sound, MBP is already up or rising — wherever
    // the utterance has 100 ms before the bilabial.
    if (s >= 0.1 + 1.0 / 60.0) {
      const long kr = static_cast<long>(std::floor((s - 0.1) * 60.0));
      CHECK(w(kr) > 0.001f);
      CHECK(w(kr) <= std::max({w(ks - 1), w(ks), w(ks + 1)}));
      ++anticipated;
    }
  }
  CHECK(bilabials == 10);
  CHECK(anticipated == 9);  // all but the first "b" (13 ms into the audio)
}

TEST_CASE("say: --stdin speaks each line: blank lines are skipped, bad lines reported", "[say][devices_and_ports][tsan]") {
  const nt::ScratchDir scratch("say-stdin");
  const std::string csv = (scratch.path() / "stdin.csv").string();
  const std::string phonemes = (scratch.path() / "stdin.jsonl").string();
  const std::string text = (scratch.path() / "stdin.txt").string();
  std::ofstream(text, std::ios::binary) << "Hello there.\n\n   \nIt is 42 degrees.\n\377\n";
  const auto say = nt::run_jali("say --stdin --no-play --csv " + csv + " --phonemes-out " + phonemes + " <" + text,
                                nt::Stderr::WithStdout);
  const std::string& out = say.out;
  INFO(out);
  CHECK(say.exit_code == 1);  // one line failed
  CHECK(out.find("<stdin>:5: byte 0: invalid UTF-8 sequence") != std::string::npos);
  CHECK(out.find("2 utterance(s)") != std::string::npos);
  const AlignedSpeech speech = read_phoneme_file(phonemes);
  REQUIRE(speech.words.size() == 6);
  CHECK(speech.words[0].text == "Hello");
  CHECK(speech.words[4].text == "42");
  // The CSV covers both utterances back to back.
  const auto rows = nt::lines_of(nt::read_file(csv));
  CHECK(rows.size() >= static_cast<std::size_t>(speech.duration.seconds * 60.0));
  CHECK(rows.size() <= static_cast<std::size_t>(speech.duration.seconds * 60.0) + 4);
}

TEST_CASE("say: usage errors are one clear line", "[say][devices_and_ports][tsan]") {
  const auto usage = nt::run_jali("say", nt::Stderr::WithStdout);
  CHECK(usage.exit_code != 0);
  CHECK(usage.out.find("give TEXT or --stdin") != std::string::npos);
  const auto voice = nt::run_jali("say hi --no-play --voice nope", nt::Stderr::WithStdout);
  CHECK(voice.exit_code != 0);
  CHECK(voice.out.find("unknown voice 'nope'") != std::string::npos);
}
