// Ingest over OSC: phoneme events and live controls, decoded from packets we build, from liblo's
// oscsend (a real third-party sender), and refused when malformed, oversized or mistyped.
#include <catch2/catch.hpp>

#include <mutex>
#include <vector>

#include "net/ingest.h"
#include "net/osc_listener.h"
#include "net/osc_writer.h"
#include "support/child_process.h"

using namespace jali;
using namespace jali::net;
using namespace std::chrono_literals;

namespace {

// Records what the listener thread delivers (the test thread reads after eventually()).
struct Recorder final : IngestSink {
  std::mutex mu;
  std::vector<IngestPhoneme> phonemes;
  std::vector<IngestControl> controls;
  void on_phoneme(const IngestPhoneme& p) noexcept override {
    std::lock_guard l(mu);
    phonemes.push_back(p);
  }
  void on_control(const IngestControl& c) noexcept override {
    std::lock_guard l(mu);
    controls.push_back(c);
  }
  std::size_t size() {
    std::lock_guard l(mu);
    return phonemes.size() + controls.size();
  }
};

struct Packet {
  std::array<std::byte, 256> buf{};
  OscWriter w{buf};
  std::vector<std::byte> bytes() const { return {w.packet().begin(), w.packet().end()}; }
};

int oscsend(const std::string& host, std::uint16_t port, const std::vector<std::string>& args) {
  std::vector<std::string> argv{"oscsend", host, std::to_string(port)};
  argv.insert(argv.end(), args.begin(), args.end());
  test::Child c(argv);
  return c.wait(5000ms);
}

}  // namespace

TEST_CASE("a /jali/phoneme message decodes into a phoneme event", "[ingest]") {
  Recorder rec;
  IngestCounters n;
  Packet p;
  REQUIRE(p.w.begin_message("/jali/phoneme", "isffiii"));
  p.w.add_int32(3);
  p.w.add_string("AH1");
  p.w.add_float32(2.54f);
  p.w.add_float32(2.83f);
  p.w.add_int32(-1);  // stress from the label's digit
  p.w.add_int32(12);
  p.w.add_int32(1 | 4);
  REQUIRE(p.w.end_message());
  decode_ingest(p.bytes(), rec, n);
  REQUIRE(rec.phonemes.size() == 1);
  const auto& e = rec.phonemes[0];
  CHECK(e.stream == 3);
  CHECK(e.event.phoneme == Phoneme::UX);  // ARPAbet AH1 is Apple UX (docs/model.md)
  CHECK(e.event.stress == Stress::Primary);
  CHECK(e.event.start.seconds == Approx(2.54).margin(1e-6));
  CHECK(e.event.end.seconds == Approx(2.83).margin(1e-6));
  CHECK(e.event.word == 12);
  CHECK(e.event.word_first);
  CHECK_FALSE(e.event.word_last);
  CHECK(e.event.destressed_word);
  CHECK(n.phonemes == 1);
  CHECK(n.malformed == 0);
}

TEST_CASE("ingest refuses wrong types, bad values and unknown addresses, counting each", "[ingest]") {
  Recorder rec;
  IngestCounters n;
  auto send = [&](auto build) {
    Packet p;
    build(p.w);
    REQUIRE(p.w.complete());
    decode_ingest(p.bytes(), rec, n);
  };
  send([](OscWriter& w) {  // start as a string
    w.begin_message("/jali/phoneme", "isfs"), w.add_int32(0), w.add_string("T"), w.add_float32(0), w.add_string("1"), w.end_message();
  });
  CHECK(n.bad_arguments == 1);
  send([](OscWriter& w) {  // end before start
    w.begin_message("/jali/phoneme", "isff"), w.add_int32(0), w.add_string("T"), w.add_float32(1), w.add_float32(0.5f), w.end_message();
  });
  send([](OscWriter& w) {  // not an ARPAbet label
    w.begin_message("/jali/phoneme", "isff"), w.add_int32(0), w.add_string("QQ9"), w.add_float32(0), w.add_float32(1), w.end_message();
  });
  send([](OscWriter& w) {  // JA above 1
    w.begin_message("/jali/control/ja", "if"), w.add_int32(0), w.add_float32(1.5f), w.end_message();
  });
  CHECK(n.bad_values == 3);
  send([](OscWriter& w) { w.begin_message("/jali/control/jaw", "if"), w.add_int32(0), w.add_float32(0.5f), w.end_message(); });
  CHECK(n.unknown_address == 1);
  CHECK(rec.size() == 0);
  const std::vector<std::byte> garbage{std::byte{'/'}, std::byte{'x'}, std::byte{0}};
  decode_ingest(garbage, rec, n);
  CHECK(n.malformed == 1);
  CHECK(n.packets == 6);
  CHECK(rec.size() == 0);
}

TEST_CASE("controls: JA/LI overrides and release, latency, mute", "[ingest]") {
  Recorder rec;
  IngestCounters n;
  Packet p;
  REQUIRE(p.w.begin_bundle(TimeTag::immediately()));
  p.w.begin_message("/jali/control/ja", "if"), p.w.add_int32(1), p.w.add_float32(0.75f), p.w.end_message();
  p.w.begin_message("/jali/control/li", "id"), p.w.add_int32(1), p.w.add_double(-1.0), p.w.end_message();
  p.w.begin_message("/jali/control/latency", "if"), p.w.add_int32(2), p.w.add_float32(45.0f), p.w.end_message();
  p.w.begin_message("/jali/control/mute", "iT"), p.w.add_int32(2), p.w.end_message();
  REQUIRE(p.w.end_bundle());
  decode_ingest(p.bytes(), rec, n);
  REQUIRE(rec.controls.size() == 4);
  CHECK(rec.controls[0].kind == ControlKind::JawOverride);
  CHECK(rec.controls[0].value == 0.75f);
  CHECK_FALSE(rec.controls[0].release);
  CHECK(rec.controls[1].kind == ControlKind::LipOverride);
  CHECK(rec.controls[1].release);
  CHECK(rec.controls[2].kind == ControlKind::LatencyMs);
  CHECK(rec.controls[2].value == 45.0f);
  CHECK(rec.controls[3].kind == ControlKind::Mute);
  CHECK(rec.controls[3].value == 1.0f);
  CHECK(rec.controls[3].stream == 2);
}

TEST_CASE("oscsend delivers phoneme events and a JA/LI override to the listener", "[ingest][oscsend]") {
  Recorder rec;
  OscListener listener(ListenerConfig::loopback(0), rec);
  const std::uint16_t port = listener.local_endpoint().port();
  REQUIRE(oscsend("127.0.0.1", port, {"/jali/phoneme", "isffiii", "0", "W", "2.49", "2.54", "0", "4", "1"}) == 0);
  REQUIRE(oscsend("127.0.0.1", port, {"/jali/phoneme", "isff", "0", "AH1", "2.54", "2.83"}) == 0);
  REQUIRE(oscsend("127.0.0.1", port, {"/jali/phoneme/apple", "isffi", "0", "t", "2.83", "3.01", "0"}) == 0);
  REQUIRE(oscsend("127.0.0.1", port, {"/jali/control/ja", "if", "0", "0.8"}) == 0);
  REQUIRE(oscsend("127.0.0.1", port, {"/jali/control/li", "if", "0", "0.3"}) == 0);
  REQUIRE(test::eventually([&] { return rec.size() == 5; }));
  std::lock_guard l(rec.mu);
  REQUIRE(rec.phonemes.size() == 3);
  CHECK(rec.phonemes[0].event.phoneme == Phoneme::w);
  CHECK(rec.phonemes[0].event.start.seconds == Approx(2.49).margin(1e-6));
  CHECK(rec.phonemes[0].event.end.seconds == Approx(2.54).margin(1e-6));
  CHECK(rec.phonemes[0].event.word == 4);
  CHECK(rec.phonemes[0].event.word_first);
  CHECK(rec.phonemes[1].event.phoneme == Phoneme::UX);
  CHECK(rec.phonemes[1].event.stress == Stress::Primary);
  CHECK(rec.phonemes[1].event.word == PhonemeEvent::kNoWord);
  CHECK(rec.phonemes[2].event.phoneme == Phoneme::t);
  CHECK(rec.phonemes[2].event.end.seconds == Approx(3.01).margin(1e-6));
  REQUIRE(rec.controls.size() == 2);
  CHECK(rec.controls[0].kind == ControlKind::JawOverride);
  CHECK(rec.controls[0].value == Approx(0.8f));
  CHECK(rec.controls[1].kind == ControlKind::LipOverride);
  CHECK(rec.controls[1].value == Approx(0.3f));
  CHECK(listener.counters().phonemes == 3);
  CHECK(listener.counters().controls == 2);
}

TEST_CASE("a wrong type tag from oscsend changes nothing and moves a counter", "[ingest][oscsend]") {
  Recorder rec;
  OscListener listener(ListenerConfig::loopback(0), rec);
  const std::uint16_t port = listener.local_endpoint().port();
  REQUIRE(oscsend("127.0.0.1", port, {"/jali/control/ja", "is", "0", "high"}) == 0);
  REQUIRE(oscsend("127.0.0.1", port, {"/jali/phoneme", "iiff", "0", "5", "0", "1"}) == 0);
  REQUIRE(test::eventually([&] { return listener.counters().bad_arguments == 2; }));
  CHECK(rec.size() == 0);
  CHECK(listener.counters().packets == 2);
}

TEST_CASE("the listener binds loopback only: a packet to another address never arrives", "[ingest]") {
  Recorder rec;
  OscListener listener(ListenerConfig::loopback(0), rec);
  const std::uint16_t port = listener.local_endpoint().port();
  CHECK(listener.local_endpoint().to_string() == "127.0.0.1:" + std::to_string(port));
  Packet p;
  p.w.begin_message("/jali/control/ja", "if"), p.w.add_int32(0), p.w.add_float32(0.5f), p.w.end_message();
  UdpSocket s = UdpSocket::for_sending(AF_INET);
  // 127.0.0.2 is a loopback address too, but not the one we listen on.
  s.send_to(p.w.packet(), parse_endpoint("127.0.0.2:" + std::to_string(port)));
  std::this_thread::sleep_for(200ms);
  CHECK(listener.counters().packets == 0);
  CHECK(rec.size() == 0);
  // The same packet to the listening address is accepted (so the one above was not lost by chance).
  s.send_to(p.w.packet(), parse_endpoint("127.0.0.1:" + std::to_string(port)));
  REQUIRE(test::eventually([&] { return rec.size() == 1; }));
}

TEST_CASE("oversized and malformed datagrams are dropped and counted", "[ingest]") {
  Recorder rec;
  ListenerConfig cfg = ListenerConfig::loopback(0);
  cfg.max_packet = 64;
  OscListener listener(cfg, rec);
  const Endpoint to = parse_endpoint("127.0.0.1:" + std::to_string(listener.local_endpoint().port()));
  UdpSocket s = UdpSocket::for_sending(AF_INET);
  std::array<std::byte, 256> big{};
  OscWriter w(big);
  w.begin_message("/jali/control/ja", "ifs"), w.add_int32(0), w.add_float32(0.5f),
      w.add_string(std::string(100, 'x')), w.end_message();
  REQUIRE(w.size() > 64);
  s.send_to(w.packet(), to);
  const std::array<std::byte, 8> junk{std::byte{'#'}, std::byte{'b'}, std::byte{'u'}, std::byte{'n'},
                                      std::byte{1}, std::byte{2}, std::byte{3}, std::byte{4}};
  s.send_to(junk, to);
  s.send_to({}, to);
  REQUIRE(test::eventually([&] { return listener.counters().packets == 3; }));
  // A datagram is counted in packets first, then as oversized or malformed: once the listener
  // has stopped, the third one's second count is in too.
  listener.stop();
  CHECK(listener.counters().oversized == 1);
  CHECK(listener.counters().malformed == 2);
  CHECK(rec.size() == 0);
}
