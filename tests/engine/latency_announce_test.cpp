// A live latency control is re-announced (docs/protocol.md, "Announcement"): the engine states
// on every frame the look-ahead it was released with (Frame::latency_us), and the native
// encoder sends a fresh /jali/announce before the first frame whose look-ahead differs from the
// one it last announced, not only at its next period, so a receiver that delays its sound by
// the announced value follows the change at once.
#include <catch2/catch.hpp>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "support/engine_test_support.h"
#include "net/frame_encoder.h"
#include "support/child_process.h"
#include "net/osc_reader.h"

using namespace jali;
using namespace jali::test;
using namespace std::chrono_literals;

namespace {

// What a native receiver sees, in datagram order: each announcement's look-ahead (ms) and the
// index of each frame.
struct Wire final : net::DatagramSink, net::OscHandler {
  struct Event {
    bool announce;
    double value;  // announce: look-ahead ms; frame: k
  };
  std::vector<Event> events;

  void on_datagram(std::span<const std::byte> datagram) noexcept override {
    CHECK(net::decode_osc(datagram, *this) == net::OscError::None);
  }
  void on_message(const net::OscMessage& m, net::TimeTag) noexcept override {
    std::vector<double> numbers;
    for (auto rd = m.reader(); !rd.done();) {
      const net::OscArgument a = rd.next();
      if (a.is_number()) numbers.push_back(a.as_double());
    }
    // announce: version, visemes, fps, L; frame: stream, k, t, JA, LI, jaw
    if (m.address() == "/jali/announce" && numbers.size() == 4) events.push_back({true, numbers[3]});
    if (m.address() == "/jali/frame" && numbers.size() == 6) events.push_back({false, numbers[1]});
  }
};

// Pushes samples [pos, to) of `audio` in device-sized blocks and waits until the worker has taken
// them, so every frame they release is out.
void push_until(engine::StreamInput& in, const std::vector<float>& audio, std::size_t& pos, std::size_t to) {
  while (pos < to) {
    const std::size_t n = std::min<std::size_t>(256, to - pos);
    while (!in.push_audio(std::span<const float>(audio).subspan(pos, n), pos, rt::steady_now_ns()))
      std::this_thread::yield();
    pos += n;
  }
  while (in.in_flight_frames() > 0) std::this_thread::sleep_for(1ms);
}

}  // namespace

TEST_CASE("a latency control is announced before the first frame released under it", "[engine][announce]") {
  const Utterance u = load_utterance("espeak_bilabial");
  const auto& audio = u.clip.samples;
  sinks::MemorySink sink;  // before the engine: its destructor still drains into the sink
  engine::Engine e;
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = u.clip.sample_rate;
  sc.pipeline.latency = 0.1;
  e.add_stream(sc);
  e.add_sink(sink);
  e.start();
  for (const auto& p : u.speech.phonemes) e.input(0).push_phoneme(p, 0);
  std::size_t pos = 0;
  push_until(e.input(0), audio, pos, audio.size() / 3);
  const std::uint64_t before = e.stats().streams.at(0).frames;
  REQUIRE(e.input(0).push_control(engine::StreamControl::latency(0.4)));
  REQUIRE(test::eventually([&] { return e.stats().streams.at(0).controls_applied == 1; }));
  push_until(e.input(0), audio, pos, audio.size());
  e.input(0).end_of_input(rt::steady_now_ns());
  REQUIRE(e.wait_finished(30s));
  e.stop();

  // Each frame states the look-ahead in force when it was released.
  const std::vector<Frame>& frames = sink.frames(0);
  REQUIRE(before > 0);
  REQUIRE(frames.size() > before + 60);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    INFO("frame " << k << " of " << frames.size() << ", control after " << before);
    REQUIRE(frames[k].latency_us == (k < before ? 100000 : 400000));
  }

  // Encoded: the periodic announcements (before every 60th frame) plus one before frame
  // `before`, each stating the look-ahead of the frame after it.
  net::EncoderConfig ec;
  ec.latency_ms = 100.0f;
  net::FrameEncoder encoder(ec);
  Wire wire;
  for (const Frame& f : frames) REQUIRE(encoder.encode(f, net::TimeTag::immediately(), wire) > 0);
  std::size_t k = 0;
  bool announced = false;
  double announced_ms = 0.0;
  for (const Wire::Event& ev : wire.events) {
    if (ev.announce) {
      announced = true;
      announced_ms = ev.value;
      continue;
    }
    INFO("frame " << k << ", control after " << before);
    REQUIRE(ev.value == static_cast<double>(k));
    CHECK(announced == (k % 60 == 0 || k == before));
    if (announced) CHECK(announced_ms == (k < before ? 100.0 : 400.0));
    announced = false;
    ++k;
  }
  CHECK(k == frames.size());
}

TEST_CASE("a frame that states no look-ahead is announced with the encoder's configured one", "[announce]") {
  net::EncoderConfig ec;
  ec.latency_ms = 25.0f;
  ec.announce_every = 2;
  net::FrameEncoder encoder(ec);
  Wire wire;
  Frame f;  // latency_us -1: an offline render's frame
  for (int i = 0; i < 3; ++i) REQUIRE(encoder.encode(f, net::TimeTag::immediately(), wire) > 0);
  std::vector<double> announced;
  for (const Wire::Event& ev : wire.events)
    if (ev.announce) announced.push_back(ev.value);
  CHECK(announced == std::vector<double>{25.0, 25.0});  // before frames 0 and 2
}
