// A real third-party receiver: liblo's oscdump captures what the publisher sends for every
// profile; its text output is parsed and checked against the generated frames.
// oscdump prints one line per message: "<ntp sec hex>.<ntp frac hex> <address> <types> <args>".
#include <catch2/catch.hpp>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/sinks/publisher.h"
#include "runtime/rt/wall_clock.h"
#include "net/retarget_map.h"
#include "support/child_process.h"
#include "support/files.h"
#include "support/net_test_support.h"

using namespace jali;
using namespace jali::net;
using namespace jali::sinks;
using namespace std::chrono_literals;

namespace {

struct DumpLine {
  std::string tag, address, types;
  std::vector<std::string> args;
};

std::vector<DumpLine> parse_oscdump(const std::string& text) {
  std::vector<DumpLine> out;
  for (const auto& l : test::lines_of(text)) {
    std::istringstream in(l);
    DumpLine d;
    if (!(in >> d.tag >> d.address)) continue;
    if (d.address.empty() || d.address[0] != '/') continue;
    // The type string is absent from oscdump's line when a message has no arguments.
    std::string rest;
    std::getline(in, rest);
    std::istringstream r(rest);
    if (!(r >> d.types)) d.types.clear();
    for (std::string a; r >> a;) d.args.push_back(a);
    out.push_back(std::move(d));
  }
  return out;
}

std::string unquote(const std::string& s) {
  return s.size() >= 2 && s.front() == '"' && s.back() == '"' ? s.substr(1, s.size() - 2) : s;
}

// Runs oscdump on a free port, waits until it receives, publishes `frames` generated frames
// to it with `profile`, and returns the parsed lines of the frames' messages.
std::vector<DumpLine> capture(const std::string& profile, int frames, std::int64_t& first_present_ns,
                              std::int64_t spacing_ns) {
  const std::uint16_t port = test::free_port();
  test::Child dump({"oscdump", "-L", std::to_string(port)});
  REQUIRE(dump.started());
  // Readiness: probe until oscdump prints a probe message.
  {
    UdpSocket probe = UdpSocket::for_sending(AF_INET);
    std::array<std::byte, 32> buf{};
    OscWriter w(buf);
    w.begin_message("/probe", "");
    w.end_message();
    const Endpoint to = parse_endpoint("127.0.0.1:" + std::to_string(port));
    REQUIRE(test::eventually([&] {
      probe.send_to(w.packet(), to);
      return dump.output().find("/probe") != std::string::npos;
    }));
  }
  PublisherConfig cfg;
  DestinationConfig d;
  d.endpoint = parse_endpoint("127.0.0.1:" + std::to_string(port));
  d.encoder.profile = find_profile(profile);
  d.encoder.announce_every = 1000;
  cfg.destinations.push_back(std::move(d));
  Publisher pub(cfg);
  first_present_ns = rt::steady_now_ns() + 50'000'000;
  for (int k = 0; k < frames; ++k) {
    REQUIRE(pub.submit(test::make_frame(static_cast<std::uint64_t>(k)), first_present_ns + k * spacing_ns));
    std::this_thread::sleep_for(1ms);  // a gentle rate: oscdump's socket buffer never overflows
  }
  pub.stop();
  const auto st = pub.stats();
  CHECK(st.frames_published == static_cast<std::uint64_t>(frames));
  CHECK(st.datagrams_dropped == 0);
  CHECK(st.send_errors == 0);
  CHECK(st.encode_errors == 0);
  first_present_ns = pub.to_unix_ns(first_present_ns);
  const bool osc = profile.find("-osc") != std::string::npos;
  const std::size_t channels = osc ? RetargetMap::parse(find_profile(profile)->default_map, "map").channels() : 0;
  std::vector<DumpLine> lines;
  // Wait until oscdump has printed the last frame's closing message.
  test::eventually([&] {
    lines = parse_oscdump(dump.output());
    std::size_t n = 0, messages = 0;
    for (const auto& l : lines) {
      if (l.address == "/jali/visemes" || l.address == "/VMC/Ext/Blend/Apply") ++n;
      if (l.address != "/probe") ++messages;
    }
    return osc ? messages >= channels * static_cast<std::size_t>(frames) : n >= static_cast<std::size_t>(frames);
  });
  std::this_thread::sleep_for(200ms);
  lines = parse_oscdump(dump.output());
  dump.terminate();
  std::erase_if(lines, [](const DumpLine& l) { return l.address == "/probe"; });
  return lines;
}

double to_double(const std::string& s) { return std::stod(s); }

std::int64_t tag_to_unix_ns(const std::string& tag) {
  const auto dot = tag.find('.');
  const std::uint64_t sec = std::stoull(tag.substr(0, dot), nullptr, 16);
  const std::uint64_t frac = std::stoull(tag.substr(dot + 1), nullptr, 16);
  return TimeTag{(sec << 32) | frac}.to_unix_ns();
}

}  // namespace

TEST_CASE("oscdump receives the native profile: every frame, its fields, its time tag", "[oscdump]") {
  constexpr int kFrames = 40;
  constexpr std::int64_t kSpacing = 16'666'667;
  std::int64_t first = 0;
  const auto lines = capture("native", kFrames, first, kSpacing);
  int frames = 0, seq = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& l = lines[i];
    if (l.address == "/jali/seq") {
      CHECK(l.types == "i");
      CHECK(std::stoi(l.args.at(0)) == seq++);
    } else if (l.address == "/jali/frame") {
      const Frame f = test::make_frame(static_cast<std::uint64_t>(frames));
      REQUIRE(l.types == "ihdfff");
      REQUIRE(l.args.size() == 6);
      CHECK(std::stoll(l.args[1]) == frames);
      CHECK(to_double(l.args[2]) == Approx(f.t.seconds).margin(1e-6));
      CHECK(to_double(l.args[3]) == Approx(f.ja).margin(1e-6));
      CHECK(to_double(l.args[4]) == Approx(f.li).margin(1e-6));
      CHECK(to_double(l.args[5]) == Approx(f.jaw).margin(1e-6));
      // The time tag is the frame's presentation time (to the 2^-32 s of NTP).
      CHECK(std::llabs(tag_to_unix_ns(l.tag) - (first + frames * kSpacing)) <= 1);
      REQUIRE(i + 1 < lines.size());
      const auto& v = lines[i + 1];
      CHECK(v.address == "/jali/visemes");
      CHECK(v.types == "i" + std::string(kVisemeCount, 'f'));
      REQUIRE(v.args.size() == 1 + kVisemeCount);
      for (int k = 0; k < kVisemeCount; ++k)
        CHECK(to_double(v.args[static_cast<std::size_t>(k) + 1]) ==
              Approx(f.visemes[static_cast<std::size_t>(k)]).margin(1e-6));
      CHECK(v.tag == l.tag);
      ++frames;
    } else if (l.address == "/jali/names") {
      CHECK(l.types == std::string(kVisemeCount, 's'));
      CHECK(unquote(l.args.at(0)) == "Ah");
      CHECK(unquote(l.args.at(kVisemeCount - 1)) == "GK");
    } else {
      CHECK((l.address == "/jali/visemes" || l.address == "/jali/announce"));
    }
  }
  CHECK(frames == kFrames);
  CHECK(seq == kFrames + 1);  // one announcement datagram, then one datagram per frame
}

TEST_CASE("oscdump receives the VMC profiles: Val per channel, one Apply per frame", "[oscdump]") {
  for (const std::string profile : {"vmc", "vmc1", "arkit", "oculus"}) {
    INFO("profile " << profile);
    constexpr int kFrames = 25;
    std::int64_t first = 0;
    const auto lines = capture(profile, kFrames, first, 10'000'000);
    Retargeter expect(RetargetMap::parse(find_profile(profile)->default_map, "map"));
    int frame = 0;
    std::size_t channel = 0;
    std::vector<float> values;
    {
      const auto v = expect.apply(test::make_frame(0));
      values.assign(v.begin(), v.end());
    }
    for (const auto& l : lines) {
      if (l.address == "/VMC/Ext/Blend/Val") {
        REQUIRE(l.types == "sf");
        REQUIRE(channel < values.size());
        CHECK(unquote(l.args.at(0)) == expect.map().names()[channel]);
        CHECK(to_double(l.args.at(1)) == Approx(values[channel]).margin(1e-6));
        ++channel;
      } else {
        REQUIRE(l.address == "/VMC/Ext/Blend/Apply");
        CHECK(l.types.empty());
        CHECK(channel == values.size());  // every channel before the Apply
        ++frame;
        channel = 0;
        const auto v = expect.apply(test::make_frame(static_cast<std::uint64_t>(frame)));
        values.assign(v.begin(), v.end());
      }
    }
    CHECK(frame == kFrames);  // one Apply per frame, no more, no less
    CHECK(channel == 0);
  }
}

TEST_CASE("oscdump receives arkit-osc: /arkit/<name> floats, frames by time tag", "[oscdump]") {
  constexpr int kFrames = 20;
  std::int64_t first = 0;
  const auto lines = capture("arkit-osc", kFrames, first, 10'000'000);
  Retargeter expect(RetargetMap::parse(find_profile("arkit-osc")->default_map, "arkit.map"));
  const std::size_t n = expect.map().channels();
  REQUIRE(lines.size() == n * kFrames);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t frame = i / n, c = i % n;
    const auto v = expect.apply(test::make_frame(frame));
    CHECK(lines[i].address == "/arkit/" + expect.map().names()[c]);
    CHECK(lines[i].types == "f");
    CHECK(to_double(lines[i].args.at(0)) == Approx(v[c]).margin(1e-6));
    CHECK(lines[i].tag == lines[frame * n].tag);
  }
}
