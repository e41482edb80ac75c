// The publisher: several destinations at once (IPv4 and IPv6, different profiles), the command
// line's destination options, and counters.
#include <catch2/catch.hpp>

#include <fstream>

#include "net/destinations.h"
#include "runtime/sinks/publisher.h"
#include "runtime/rt/wall_clock.h"
#include "net/stream_monitor.h"
#include "support/net_test_support.h"
#include "support/scratch_dir.h"
#include "coarticulation/vocabulary/input_error.h"

using namespace jali;
using namespace jali::net;
using namespace jali::sinks;
using namespace std::chrono_literals;

namespace {

// Receives on a bound socket into a StreamMonitor until `frames` frames arrived or time is up.
StreamReport receive(UdpSocket& s, std::uint64_t frames, std::vector<MonitoredFrame>* got = nullptr) {
  StreamMonitor mon([&](const MonitoredFrame& f) {
    if (got != nullptr) got->push_back(f);
  });
  std::vector<std::byte> buf(65536);
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (mon.frames() < frames && std::chrono::steady_clock::now() < end) {
    const long n = s.receive(buf, 50);
    if (n > 0) mon.on_datagram(std::span<const std::byte>(buf.data(), static_cast<std::size_t>(n)), rt::unix_now_ns());
  }
  mon.finish();
  return mon.report();
}

}  // namespace

TEST_CASE("one publisher feeds an IPv4 native and an IPv6 vmc destination", "[publisher]") {
  UdpSocket v4 = UdpSocket::bound(parse_endpoint("127.0.0.1:0"));
  UdpSocket v6 = UdpSocket::bound(parse_endpoint("[::1]:0"));
  const auto dests = destinations_from_options(
      {v4.local_endpoint().to_string(), v6.local_endpoint().to_string()}, {"native", "vmc"}, {});
  REQUIRE(dests.size() == 2);
  CHECK(dests[1].endpoint.family() == AF_INET6);
  PublisherConfig cfg;
  cfg.destinations = dests;
  constexpr int kFrames = 30;
  std::vector<MonitoredFrame> native, vmc;
  StreamReport r4, r6;
  {
    Publisher pub(cfg);
    CHECK(pub.destinations() == 2);
    std::thread producer([&] {
      for (int k = 0; k < kFrames; ++k) {
        pub.submit(test::make_frame(static_cast<std::uint64_t>(k), 4));
        std::this_thread::sleep_for(1ms);
      }
    });
    r4 = receive(v4, kFrames, &native);
    r6 = receive(v6, kFrames, &vmc);
    producer.join();
    pub.stop();
    const auto st = pub.stats();
    CHECK(st.frames_submitted == kFrames);
    CHECK(st.frames_published == kFrames);
    CHECK(st.frames_dropped == 0);
    CHECK(st.send_errors == 0);
  }
  CHECK(r4.frames == kFrames);
  CHECK(r4.lost == 0);
  CHECK(r6.frames == kFrames);
  REQUIRE(native.size() == kFrames);
  CHECK(native[7].index == 7);
  CHECK(native[7].stream == 4);
  REQUIRE(vmc.size() == kFrames);
  CHECK(vmc[0].kind == MonitoredFrame::Kind::Vmc);
  CHECK(vmc[0].values.size() == 5);
}

TEST_CASE("destination options: pairing, default ports, maps and clear errors", "[publisher]") {
  const auto d = destinations_from_options({"127.0.0.1:9000", "localhost", "[::1]:7000"}, {"arkit"}, {});
  REQUIRE(d.size() == 3);
  CHECK(d[0].encoder.profile->name == "arkit");
  CHECK(d[1].encoder.profile->name == "arkit");  // the last --profile repeats
  CHECK(d[1].endpoint.port() == kVmcDefaultPort);
  CHECK(d[2].endpoint.to_string() == "[::1]:7000");
  CHECK(destinations_from_options({"9001"}, {}, {})[0].endpoint.to_string() == "127.0.0.1:9001");
  CHECK(destinations_from_options({"127.0.0.1"}, {}, {})[0].endpoint.port() == kNativeDefaultPort);

  const test::ScratchDir scratch("user-map");
  const std::string map = (scratch.path() / "user.map").string();
  {
    std::ofstream out(map);
    out << "# my rig\nMouthOpen = jaw\nLipsTogether = MBP\n";
  }
  const auto m = destinations_from_options({"127.0.0.1:9000"}, {"vmc"}, {map});
  REQUIRE(m[0].encoder.map.has_value());
  CHECK(m[0].encoder.map->names() == std::vector<std::string>{"MouthOpen", "LipsTogether"});
  std::remove(map.c_str());

  CHECK_THROWS_WITH(destinations_from_options({"127.0.0.1:9000"}, {"maya"}, {}),
                    "--profile 'maya': expected one of native, vmc, vmc1, arkit, arkit-osc, oculus, oculus-osc");
  CHECK_THROWS_WITH(destinations_from_options({"127.0.0.1:99999"}, {}, {}),
                    "--osc '127.0.0.1:99999': expected HOST:PORT with PORT in 0..65535");
  CHECK_THROWS_WITH(destinations_from_options({"::1:9000"}, {}, {}),
                    "--osc '::1:9000': an IPv6 address needs brackets: '[::1]:PORT'");
  CHECK_THROWS_WITH(destinations_from_options({"127.0.0.1:9000"}, {"native"}, {"x.map"}),
                    "--map 'x.map': the native profile takes no map (it sends JALI visemes as they are)");
  CHECK_THROWS_AS(destinations_from_options({"127.0.0.1:1", "127.0.0.1:2"}, {}, {"a", "b", "c"}), InputError);
}

TEST_CASE("a full queue drops frames and counts them instead of blocking the producer", "[publisher]") {
  UdpSocket sink = UdpSocket::bound(parse_endpoint("127.0.0.1:0"));
  PublisherConfig cfg;
  cfg.queue_capacity = 4;
  cfg.destinations = destinations_from_options({sink.local_endpoint().to_string()}, {"arkit"}, {});
  Publisher pub(cfg);
  // Submit many frames back to back; whatever the publisher thread manages, every frame is
  // either accepted or counted as dropped, and submit never waits.
  constexpr int kFrames = 5000;
  int accepted = 0;
  for (int k = 0; k < kFrames; ++k) accepted += pub.submit(test::make_frame(static_cast<std::uint64_t>(k))) ? 1 : 0;
  pub.stop();
  const auto st = pub.stats();
  CHECK(st.frames_submitted == static_cast<std::uint64_t>(accepted));
  CHECK(st.frames_submitted + st.frames_dropped == kFrames);
  CHECK(st.frames_published == st.frames_submitted);
}

TEST_CASE("frames queued together leave in batches, every one of them, in order, counted once sent", "[publisher]") {
  UdpSocket rx = UdpSocket::bound(parse_endpoint("127.0.0.1:0"));
  REQUIRE(rx.set_receive_buffer(4 << 20));
  PublisherConfig cfg;
  cfg.queue_capacity = 1024;
  cfg.destinations = destinations_from_options({rx.local_endpoint().to_string()}, {"native"}, {});
  // Many streams due at once: 600 frames queued before the publisher thread can take them.
  constexpr int kStreams = 6, kFramesEach = 100;
  std::vector<MonitoredFrame> got;
  StreamReport report;
  {
    Publisher pub(cfg);
    for (int k = 0; k < kFramesEach; ++k)
      for (int s = 0; s < kStreams; ++s)
        REQUIRE(pub.submit(test::make_frame(static_cast<std::uint64_t>(k), static_cast<std::uint32_t>(s))));
    // Whenever a frame is counted as published, its datagrams are counted as sent.
    for (int polls = 0; polls < 2000; ++polls) {
      const auto st = pub.stats();
      CHECK(st.datagrams_sent >= st.frames_published);
      if (st.frames_published == kStreams * kFramesEach) break;
      std::this_thread::sleep_for(100us);
    }
    report = receive(rx, kStreams * kFramesEach, &got);
    pub.stop();
    const auto st = pub.stats();
    CHECK(st.frames_published == kStreams * kFramesEach);
    CHECK(st.datagrams_sent >= st.frames_published);
    CHECK(st.datagrams_dropped == 0);
    CHECK(st.send_errors == 0);
  }
  CHECK(report.frames == kStreams * kFramesEach);
  CHECK(report.lost == 0);
  REQUIRE(got.size() == kStreams * kFramesEach);
  for (std::size_t i = 0; i < got.size(); ++i) {
    CHECK(got[i].stream == i % kStreams);
    CHECK(static_cast<std::size_t>(got[i].index) == i / kStreams);
  }
}
