// Frame encoding per profile: message layout, sequence numbers, announcements, and splitting
// into several datagrams below max_datagram.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "net/frame_encoder.h"
#include "net/osc_reader.h"
#include "net/stream_monitor.h"
#include "support/net_test_support.h"
#include "coarticulation/vocabulary/input_error.h"

using namespace jali;
using namespace jali::net;

namespace {

struct Capture final : DatagramSink {
  std::vector<std::vector<std::byte>> datagrams;
  void on_datagram(std::span<const std::byte> d) noexcept override { datagrams.emplace_back(d.begin(), d.end()); }
};

struct Msg {
  std::string address, types;
  TimeTag tag;
  std::vector<OscArgument> args;
  std::vector<std::string> strings;
};
struct Collect final : OscHandler {
  std::vector<Msg> msgs;
  void on_message(const OscMessage& m, TimeTag tag) noexcept override {
    Msg x{std::string(m.address()), std::string(m.types()), tag, {}, {}};
    auto r = m.reader();
    while (!r.done()) {
      x.args.push_back(r.next());
      x.strings.emplace_back(x.args.back().s);
    }
    msgs.push_back(std::move(x));
  }
};

std::vector<Msg> decode_all(const Capture& c) {
  Collect col;
  for (const auto& d : c.datagrams) REQUIRE(decode_osc(d, col) == OscError::None);
  return col.msgs;
}

EncoderConfig config(std::string_view profile, std::size_t max_datagram = kDefaultMaxDatagram) {
  EncoderConfig c;
  c.profile = find_profile(profile);
  REQUIRE(c.profile != nullptr);
  c.max_datagram = max_datagram;
  return c;
}

}  // namespace

TEST_CASE("native: announcement, then /jali/seq, /jali/frame and /jali/visemes per frame", "[encoder]") {
  auto cfg = config("native");
  cfg.announce_every = 3;
  cfg.fps = 50.0f;
  cfg.latency_ms = 80.0f;
  FrameEncoder enc(cfg);
  Capture cap;
  const TimeTag tag = TimeTag::from_unix_ns(1'765'000'000'000'000'000);
  for (std::uint64_t k = 0; k < 4; ++k) REQUIRE(enc.encode(test::make_frame(k, 7), tag, cap) >= 1);
  // Frames 0 and 3 are preceded by an announcement datagram: 6 datagrams, seq 0..5.
  REQUIRE(cap.datagrams.size() == 6);
  const auto msgs = decode_all(cap);
  int seq = 0, frames = 0;
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    const auto& m = msgs[i];
    CHECK(m.tag == tag);
    if (m.address == "/jali/seq") {
      CHECK(m.args.at(0).i == seq++);
    } else if (m.address == "/jali/announce") {
      CHECK(m.types == "isiff");
      CHECK(m.args[0].i == kNativeProtocolVersion);
      CHECK(m.args[2].i == kVisemeCount);
      CHECK(m.args[3].f == 50.0f);
      CHECK(m.args[4].f == 80.0f);
    } else if (m.address == "/jali/names") {
      REQUIRE(m.strings.size() == kVisemeNames.size());
      for (int v = 0; v < kVisemeCount; ++v) CHECK(m.strings[static_cast<std::size_t>(v)] == kVisemeNames[static_cast<std::size_t>(v)]);
    } else if (m.address == "/jali/frame") {
      const Frame f = test::make_frame(static_cast<std::uint64_t>(frames), 7);
      CHECK(m.types == "ihdfff");
      CHECK(m.args[0].i == 7);
      CHECK(m.args[1].h == frames);
      CHECK(m.args[2].d == f.t.seconds);
      CHECK(m.args[3].f == f.ja);
      CHECK(m.args[4].f == f.li);
      CHECK(m.args[5].f == f.jaw);
      REQUIRE(msgs.at(i + 1).address == "/jali/visemes");
      const auto& v = msgs[i + 1];
      CHECK(v.types == "i" + std::string(kVisemeCount, 'f'));
      for (int k = 0; k < kVisemeCount; ++k) CHECK(v.args[static_cast<std::size_t>(k) + 1].f == f.visemes[static_cast<std::size_t>(k)]);
      ++frames;
    }
  }
  CHECK(frames == 4);
  CHECK(seq == 6);
  CHECK(enc.next_sequence() == 6);
}

TEST_CASE("vmc: one Val per VRM preset, then exactly one Apply", "[encoder]") {
  FrameEncoder enc(config("vmc"));
  Capture cap;
  const Frame f = test::make_frame(5);
  REQUIRE(enc.encode(f, TimeTag::from_unix_ns(1), cap) == 1);
  const auto msgs = decode_all(cap);
  REQUIRE(msgs.size() == 6);
  const std::vector<std::string> names{"A", "I", "U", "E", "O"};
  Retargeter expect(RetargetMap::parse(find_profile("vmc")->default_map, "vmc.map"));
  const auto values = expect.apply(f);
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(msgs[k].address == "/VMC/Ext/Blend/Val");
    CHECK(msgs[k].types == "sf");
    CHECK(msgs[k].strings[0] == names[k]);
    CHECK(msgs[k].args[1].f == values[k]);
  }
  CHECK(msgs[5].address == "/VMC/Ext/Blend/Apply");
  CHECK(msgs[5].types.empty());
}

TEST_CASE("a frame too big for one datagram is split, keeping order and the time tag", "[encoder]") {
  auto cfg = config("arkit", 256);
  cfg.sequence = true;
  FrameEncoder enc(cfg);
  Capture cap;
  const TimeTag tag = TimeTag::from_unix_ns(1'765'000'000'500'000'000);
  const int n = enc.encode(test::make_frame(3), tag, cap);
  REQUIRE(n == static_cast<int>(cap.datagrams.size()));
  CHECK(n > 1);
  for (const auto& d : cap.datagrams) CHECK(d.size() <= 256);
  const auto msgs = decode_all(cap);
  std::vector<std::string> vals;
  int applies = 0, seqs = 0;
  for (const auto& m : msgs) {
    CHECK(m.tag == tag);
    if (m.address == "/VMC/Ext/Blend/Val") vals.push_back(m.strings[0]);
    if (m.address == "/VMC/Ext/Blend/Apply") ++applies;
    if (m.address == "/jali/seq") CHECK(m.args[0].i == seqs++);
  }
  CHECK(vals == std::vector<std::string>(enc.channels().begin(), enc.channels().end()));
  CHECK(applies == 1);
  CHECK(msgs.back().address == "/VMC/Ext/Blend/Apply");
  CHECK(seqs == n);
}

TEST_CASE("arkit-osc and oculus-osc send one /<profile>/<channel> float per channel", "[encoder]") {
  for (const auto* name : {"arkit-osc", "oculus-osc"}) {
    FrameEncoder enc(config(name));
    Capture cap;
    REQUIRE(enc.encode(test::make_frame(9), TimeTag::from_unix_ns(5), cap) == 1);
    const auto msgs = decode_all(cap);
    REQUIRE(msgs.size() == enc.channels().size());
    const std::string prefix = name == std::string("arkit-osc") ? "/arkit/" : "/oculus/";
    for (std::size_t k = 0; k < msgs.size(); ++k) {
      CHECK(msgs[k].address == prefix + enc.channels()[k]);
      CHECK(msgs[k].types == "f");
    }
  }
}

TEST_CASE("the monitor reassembles frames and counts sequence gaps", "[encoder][monitor]") {
  FrameEncoder enc(config("native"));
  Capture cap;
  for (std::uint64_t k = 0; k < 10; ++k)
    enc.encode(test::make_frame(k), TimeTag::from_unix_ns(1'765'000'000'000'000'000 + static_cast<std::int64_t>(k) * 20'000'000), cap);
  std::vector<MonitoredFrame> got;
  StreamMonitor mon([&](const MonitoredFrame& f) { got.push_back(f); });
  for (std::size_t d = 0; d < cap.datagrams.size(); ++d) {
    if (d == 4 || d == 5) continue;  // lose two datagrams
    mon.on_datagram(cap.datagrams[d], 1'765'000'000'000'000'000 + static_cast<std::int64_t>(d) * 20'000'000);
  }
  mon.finish();
  const auto r = mon.report();
  CHECK(r.lost == 2);
  CHECK(r.reordered == 0);
  CHECK(r.frames == 8);
  REQUIRE(got.size() == 8);
  CHECK(got[0].index == 0);
  CHECK(got[0].values.size() == kVisemeCount);
  CHECK(got[0].values[1].first == "Aa");
}

TEST_CASE("max_datagram outside 256..65000 is a configuration error", "[encoder]") {
  CHECK_THROWS_AS(FrameEncoder(config("vmc", 100)), InputError);
  CHECK_THROWS_AS(FrameEncoder(config("vmc", 70000)), InputError);
}
