// OSC ingest into a running Engine, driven by a real third-party sender: liblo's `oscsend`
// (Debian liblo-tools). Phoneme events shape the output, JA/LI overrides take over the fields
// and release them, mute gives neutral frames; mistyped packets, unknown streams and packets to
// another interface change nothing and move their counters.
#include <catch2/catch.hpp>

#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "support/engine_test_support.h"
#include "coarticulation/vocabulary/input_error.h"
#include "support/child_process.h"
#include "net/ingest.h"
#include "net/osc_writer.h"
#include "net/udp_socket.h"
#include "runtime/live/osc_ingest.h"
#include "runtime/rt/wall_clock.h"

using namespace jali;
using namespace jali::test;
using namespace std::chrono_literals;

namespace {

constexpr auto kMBP = static_cast<std::size_t>(Viseme::MBP);
constexpr auto kAh = static_cast<std::size_t>(Viseme::Ah);

int oscsend(std::uint16_t port, const std::vector<std::string>& args) {
  std::vector<std::string> argv{"oscsend", "127.0.0.1", std::to_string(port)};
  argv.insert(argv.end(), args.begin(), args.end());
  test::Child c(argv);
  return c.wait(5000ms);
}

engine::StreamConfig stream_config(int rate, double latency) {
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = rate;
  sc.pipeline.latency = latency;
  return sc;
}

engine::OscIngestConfig any_port() {
  engine::OscIngestConfig c;
  c.listen = "127.0.0.1:0";
  return c;
}

// Pushes samples [from, to) of `audio` in device-sized blocks and waits until the worker has
// taken all of them (so every frame that audio releases is out before the caller goes on).
void push_until(engine::StreamInput& in, const std::vector<float>& audio, std::size_t& pos, std::size_t to) {
  constexpr std::size_t kBlock = 256;
  to = std::min(to, audio.size());
  while (pos < to) {
    const std::size_t n = std::min(kBlock, to - pos);
    while (!in.push_audio(std::span<const float>(audio).subspan(pos, n), pos, rt::steady_now_ns()))
      std::this_thread::yield();
    pos += n;
  }
  while (in.in_flight_frames() > 0) std::this_thread::sleep_for(1ms);
}

engine::StreamStats stream_stats(const engine::Engine& e) { return e.stats().streams.at(0); }

std::uint64_t frames_out(const engine::Engine& e) { return stream_stats(e).frames; }

// One engine stream (rate, latency L) into a MemorySink, the set-up every test here shares. The
// sink is declared before the engine: the engine's destructor still drains frames into it.
struct OneStream {
  sinks::MemorySink sink;
  engine::Engine e;

  OneStream(int rate, double latency) {
    e.add_stream(stream_config(rate, latency));
    e.add_sink(sink);
  }

  // Pushes `audio` from `pos` to its end, ends the input and waits for the last frame.
  void finish_input(const std::vector<float>& audio, std::size_t& pos) {
    push_until(e.input(0), audio, pos, audio.size());
    e.input(0).end_of_input(rt::steady_now_ns());
    REQUIRE(e.wait_finished(30s));
  }
};

// OneStream plus OSC ingest on a free loopback port (made after the engine's last add_stream, as
// OscIngest asks; destroyed before the engine).
struct OneStreamWithIngest : OneStream {
  engine::OscIngest ingest;
  std::uint16_t port;

  OneStreamWithIngest(int rate, double latency, const engine::OscIngestConfig& config = any_port())
      : OneStream(rate, latency), ingest(config, e), port(ingest.port()) {}

  void start() {
    e.start();
    ingest.start();
  }
  // finish_input(), then the ingest and the engine stop: every counter is final.
  void finish(const std::vector<float>& audio, std::size_t& pos) {
    finish_input(audio, pos);
    ingest.stop();
    e.stop();
  }
};

// Runs `audio` with `phonemes` (pushed up front) through one stream, no controls: the reference.
std::vector<Frame> reference_frames(const std::vector<float>& audio, int rate, double latency,
                                    const std::vector<PhonemeEvent>& phonemes) {
  OneStream run(rate, latency);
  run.e.start();
  for (const auto& p : phonemes) run.e.input(0).push_phoneme(p, 0);
  std::size_t pos = 0;
  run.finish_input(audio, pos);
  run.e.stop();
  return run.sink.frames(0);
}

float max_over(const std::vector<Frame>& frames, std::size_t viseme, double from, double to) {
  float m = 0.0f;
  for (const Frame& f : frames)
    if (f.t.seconds >= from && f.t.seconds <= to) m = std::max(m, f.visemes[viseme]);
  return m;
}

}  // namespace

TEST_CASE("oscsend phoneme events reach a running engine: MBP rises around the sent M", "[osc_ingest][oscsend]") {
  const int rate = 16000;
  const std::vector<float> silence(static_cast<std::size_t>(2.0 * rate), 0.0f);
  OneStreamWithIngest run(rate, 0.2);
  CHECK(run.ingest.description() == "OSC ingest on 127.0.0.1:" + std::to_string(run.port));
  run.start();
  // ARPAbet with stress digits, as an aligner writes them, some with stress and word fields. The
  // solver settles a phoneme once the one after next is known, so the sender goes on past the
  // vowel (as an aligner keeps sending).
  REQUIRE(oscsend(run.port, {"/jali/phoneme", "isff", "0", "sil", "0", "0.5"}) == 0);
  REQUIRE(oscsend(run.port, {"/jali/phoneme", "isffiii", "0", "M", "0.5", "0.6", "0", "0", "1"}) == 0);
  REQUIRE(oscsend(run.port, {"/jali/phoneme", "isffiii", "0", "AA1", "0.6", "0.9", "1", "0", "2"}) == 0);
  REQUIRE(oscsend(run.port, {"/jali/phoneme/apple", "isff", "0", "%", "0.9", "1.4"}) == 0);
  REQUIRE(oscsend(run.port, {"/jali/phoneme", "isffiii", "0", "T", "1.4", "1.5", "-1", "1", "3"}) == 0);
  REQUIRE(oscsend(run.port, {"/jali/phoneme", "isff", "0", "sil", "1.5", "2.0"}) == 0);
  REQUIRE(test::eventually([&] { return stream_stats(run.e).phonemes_queued == 6; }));
  std::size_t pos = 0;
  run.finish(silence, pos);

  const auto s = run.ingest.stats();
  CHECK(s.packets == 6);
  CHECK(s.phonemes == 6);
  CHECK(s.dropped == 0);
  CHECK(s.unknown_stream == 0);
  const auto st = stream_stats(run.e);
  CHECK(st.phonemes_accepted == 6);
  CHECK(st.phonemes_rejected == 0);
  const auto& frames = run.sink.frames(0);
  REQUIRE(frames.size() == 120);  // 2 s at 60 fps
  const float mbp_at_m = max_over(frames, kMBP, 0.35, 0.65);
  const float mbp_early = max_over(frames, kMBP, 0.0, 0.25);
  const float mbp_late = max_over(frames, kMBP, 1.3, 2.0);
  const float ah_at_aa = max_over(frames, kAh, 0.6, 0.9);
  std::printf("\noscsend phonemes -> engine: MBP max %.3f in 0.35..0.65 s (%.3f before 0.25 s, %.3f after 1.3 s), "
              "Ah max %.3f in 0.6..0.9 s\n", mbp_at_m, mbp_early, mbp_late, ah_at_aa);
  CHECK(mbp_at_m > 0.5f);
  CHECK(mbp_early == 0.0f);
  CHECK(mbp_late < 0.01f);
  CHECK(ah_at_aa > 0.5f);
  // Exactly what the same events pushed through the API give (times as float32, as sent).
  auto ev = [](Phoneme ph, Stress st, float a, float b, std::uint32_t word, bool first, bool last) {
    PhonemeEvent p;
    p.phoneme = ph;
    p.stress = st;
    p.start = MediaTime{a};
    p.end = MediaTime{b};
    p.word = word;
    p.word_first = first;
    p.word_last = last;
    return p;
  };
  const std::uint32_t none = PhonemeEvent::kNoWord;
  const std::vector<PhonemeEvent> same = {
      ev(Phoneme::Silence, Stress::None, 0.0f, 0.5f, none, false, false),
      ev(Phoneme::m, Stress::None, 0.5f, 0.6f, 0, true, false),
      ev(Phoneme::AA, Stress::Primary, 0.6f, 0.9f, 0, false, true),
      ev(Phoneme::Silence, Stress::None, 0.9f, 1.4f, none, false, false),
      ev(Phoneme::t, Stress::None, 1.4f, 1.5f, 1, true, true),
      ev(Phoneme::Silence, Stress::None, 1.5f, 2.0f, none, false, false)};
  CHECK(max_abs_diff(frames, reference_frames(silence, rate, 0.2, same)) == 0.0);
}

TEST_CASE("oscsend JA/LI overrides take over the fields, release returns them, mute gives neutral frames",
          "[osc_ingest][oscsend]") {
  const Utterance u = load_utterance("espeak_loud_emphatic");
  const int rate = u.clip.sample_rate;
  const double latency = 0.1;
  const auto& audio = u.clip.samples;
  const std::vector<Frame> ref = reference_frames(audio, rate, latency, u.speech.phonemes);

  OneStreamWithIngest run(rate, latency);
  run.start();
  for (const auto& p : u.speech.phonemes) run.e.input(0).push_phoneme(p, 0);
  std::size_t pos = 0;
  auto controls_applied = [&](std::uint64_t n) {
    return test::eventually([&] { return stream_stats(run.e).controls_applied == n; });
  };
  push_until(run.e.input(0), audio, pos, audio.size() / 4);
  const std::uint64_t k_override = frames_out(run.e);
  // The statistics line names live controls only once a stream had some.
  const std::string line_before = engine::format_stats_line(stream_stats(run.e));
  CHECK(line_before.find("controls") == std::string::npos);
  CHECK(line_before.find("muted") == std::string::npos);
  REQUIRE(oscsend(run.port, {"/jali/control/ja", "if", "0", "0.9"}) == 0);
  REQUIRE(oscsend(run.port, {"/jali/control/li", "if", "0", "0.2"}) == 0);
  REQUIRE(controls_applied(2));
  push_until(run.e.input(0), audio, pos, audio.size() / 2);
  const std::uint64_t k_release = frames_out(run.e);
  REQUIRE(oscsend(run.port, {"/jali/control/ja", "if", "0", "-1"}) == 0);
  REQUIRE(oscsend(run.port, {"/jali/control/li", "if", "0", "-1"}) == 0);
  REQUIRE(controls_applied(4));
  push_until(run.e.input(0), audio, pos, 3 * audio.size() / 4);
  const std::uint64_t k_mute = frames_out(run.e);
  REQUIRE(oscsend(run.port, {"/jali/control/mute", "iT", "0"}) == 0);
  REQUIRE(controls_applied(5));
  CHECK(stream_stats(run.e).muted);
  run.finish(audio, pos);

  const auto s = run.ingest.stats();
  CHECK(s.controls == 5);
  CHECK(s.dropped == 0);
  const auto st = stream_stats(run.e);
  CHECK(st.controls_rejected == 0);
  const std::string line = engine::format_stats_line(st);
  std::printf("\nstatistics line after 5 controls: %s\n", line.c_str());
  CHECK(line.find("; controls 5 applied, 0 rejected, 0 dropped; muted") != std::string::npos);
  const auto& frames = run.sink.frames(0);
  // Media time keeps advancing: the same frames as without controls, consecutive.
  REQUIRE(frames.size() == ref.size());
  CHECK(run.sink.check(0).index_breaks == 0);
  CHECK(run.sink.check(0).invalid_values == 0);
  REQUIRE(k_override > 0);
  REQUIRE(k_override < k_release);
  REQUIRE(k_release < k_mute);
  REQUIRE(k_mute + 10 < frames.size());

  // A ramp of jali_ramp (0.12 s) from the last frame shown before the control: frame k-1+7.2.
  const std::uint64_t ramp_frames = 8;
  // Before the first control: untouched.
  for (std::uint64_t k = 0; k < k_override; ++k) {
    INFO("frame " << k);
    REQUIRE(frames[k].ja == ref[k].ja);
    REQUIRE(frames[k].jaw == ref[k].jaw);
  }
  // Override: continuous ramp, then exactly 0.9 / 0.2; the jaw follows the new JA.
  double max_ja_step = 0.0, max_jaw_change = 0.0;
  for (std::uint64_t k = k_override; k < k_release; ++k) {
    INFO("frame " << k);
    max_ja_step = std::max(max_ja_step, std::fabs(double(frames[k].ja) - frames[k - 1].ja));
    max_jaw_change = std::max(max_jaw_change, std::fabs(double(frames[k].jaw) - ref[k].jaw));
    if (k >= k_override + ramp_frames) {
      REQUIRE(frames[k].ja == 0.9f);
      REQUIRE(frames[k].li == 0.2f);
    }
  }
  // Smoothstep over 0.12 s: at most 1.5 × |0.9 - JA| / 7.2 frames per frame (< 0.19 for any JA).
  CHECK(max_ja_step < 0.19);
  CHECK(max_jaw_change > 0.05);
  // Release: back to exactly the audio-driven values once the ramp is over.
  for (std::uint64_t k = k_release + ramp_frames; k < frames.size(); ++k) {
    INFO("frame " << k);
    REQUIRE(frames[k].ja == ref[k].ja);
    REQUIRE(frames[k].li == ref[k].li);
    if (k < k_mute) REQUIRE(frames[k].jaw == Approx(ref[k].jaw).margin(1e-6));
  }
  // Mute: neutral frames after the slew-limited fade (~2 frames), while audio keeps flowing.
  const std::uint64_t fade_frames = 3;
  float muted_max = 0.0f, ref_max = 0.0f;
  for (std::uint64_t k = k_mute + fade_frames; k < frames.size(); ++k) {
    for (float v : frames[k].visemes) muted_max = std::max(muted_max, v);
    muted_max = std::max(muted_max, frames[k].jaw);
    for (float v : ref[k].visemes) ref_max = std::max(ref_max, v);
  }
  std::printf("\noscsend controls -> engine (espeak_loud_emphatic, L 100 ms, %zu frames): override at frame %llu, "
              "release at %llu, mute at %llu; largest JA step %.3f, largest jaw change %.3f; muted max %.3f "
              "(unmuted reference %.3f)\n",
              frames.size(), static_cast<unsigned long long>(k_override), static_cast<unsigned long long>(k_release),
              static_cast<unsigned long long>(k_mute), max_ja_step, max_jaw_change, muted_max, ref_max);
  CHECK(muted_max == 0.0f);
  CHECK(ref_max > 0.3f);  // there was speech to silence
}

// The frames VoicePipeline has released once `samples` of audio are in, at look-ahead `latency`
// (its rule: t_k + L reached and t_k inside the audio).
std::uint64_t released_frames(std::size_t samples, int rate, double latency, double fps = 60.0) {
  const double end = static_cast<double>(samples) / rate;
  std::uint64_t k = 0;
  while (true) {
    const double t = static_cast<double>(k) / fps;
    if (t >= end || t + latency > end) return k;
    ++k;
  }
}

TEST_CASE("an oscsend latency change neither re-emits nor skips frames", "[osc_ingest][oscsend]") {
  const Utterance u = load_utterance("espeak_bilabial");
  const int rate = u.clip.sample_rate;
  const auto& audio = u.clip.samples;
  const std::vector<Frame> ref = reference_frames(audio, rate, 0.1, u.speech.phonemes);
  OneStreamWithIngest run(rate, 0.1);
  run.start();
  for (const auto& p : u.speech.phonemes) run.e.input(0).push_phoneme(p, 0);
  std::size_t pos = 0;
  push_until(run.e.input(0), audio, pos, audio.size() / 3);
  const std::uint64_t before = frames_out(run.e);
  CHECK(before == released_frames(pos, rate, 0.1));
  // Longer look-ahead: nothing more comes out until the audio reaches t_k + 0.4 s.
  REQUIRE(oscsend(run.port, {"/jali/control/latency", "if", "0", "400"}) == 0);
  REQUIRE(test::eventually([&] { return stream_stats(run.e).controls_applied == 1; }));
  CHECK(stream_stats(run.e).latency_seconds == Approx(0.4));
  CHECK(frames_out(run.e) == before);
  push_until(run.e.input(0), audio, pos, 2 * audio.size() / 3);
  const std::uint64_t held = frames_out(run.e);
  CHECK(held == std::max(before, released_frames(pos, rate, static_cast<double>(0.4f))));
  // Zero look-ahead: every frame inside the audio so far comes out at once.
  REQUIRE(oscsend(run.port, {"/jali/control/latency", "if", "0", "0"}) == 0);
  REQUIRE(test::eventually([&] { return stream_stats(run.e).controls_applied == 2; }));
  // The control is counted when applied, the frames it releases a moment later in the same
  // service (a TSan run read 50 of 74 in between): wait for them, then none more than expected.
  const std::uint64_t expected_burst = released_frames(pos, rate, 0.0);
  CHECK(test::eventually([&] { return frames_out(run.e) >= expected_burst; }));
  const std::uint64_t burst = frames_out(run.e);
  CHECK(burst == expected_burst);
  run.finish(audio, pos);
  std::printf("\nlatency control (espeak_bilabial): %llu frames at L 100 ms, %llu after raising L to 400 ms and "
              "pushing %.3f s more audio, %llu right after L 0; %zu frames in all (reference %zu)\n",
              static_cast<unsigned long long>(before), static_cast<unsigned long long>(held),
              static_cast<double>(audio.size() / 3) / rate, static_cast<unsigned long long>(burst),
              run.sink.frames(0).size(), ref.size());
  CHECK(run.sink.frames(0).size() == ref.size());
  CHECK(run.sink.check(0).index_breaks == 0);
  CHECK(run.sink.check(0).invalid_values == 0);
  // Frames released before the change are those of the reference run.
  for (std::uint64_t k = 0; k < before; ++k) REQUIRE(run.sink.frames(0)[k].jaw == ref[k].jaw);
}

TEST_CASE("a wrong type tag and an unknown stream change nothing and move their counters", "[osc_ingest][oscsend]") {
  const int rate = 16000;
  const std::vector<float> silence(static_cast<std::size_t>(1.0 * rate), 0.0f);
  const std::vector<Frame> ref = reference_frames(silence, rate, 0.1, {});
  OneStreamWithIngest run(rate, 0.1);
  run.start();
  REQUIRE(oscsend(run.port, {"/jali/control/ja", "is", "0", "high"}) == 0);         // wrong type tag
  REQUIRE(oscsend(run.port, {"/jali/control/ja", "if", "7", "0.9"}) == 0);          // no stream 7
  REQUIRE(oscsend(run.port, {"/jali/phoneme", "isff", "3", "M", "0", "0.1"}) == 0);  // no stream 3
  REQUIRE(test::eventually([&] { return run.ingest.stats().packets == 3; }));
  REQUIRE(test::eventually([&] { return run.ingest.stats().unknown_stream == 2; }));
  std::size_t pos = 0;
  run.finish(silence, pos);
  const auto s = run.ingest.stats();
  std::printf("\nbad packets: %llu packets, %llu bad arguments, %llu unknown stream, %llu phonemes, %llu controls\n",
              static_cast<unsigned long long>(s.packets), static_cast<unsigned long long>(s.bad_arguments),
              static_cast<unsigned long long>(s.unknown_stream), static_cast<unsigned long long>(s.phonemes),
              static_cast<unsigned long long>(s.controls));
  CHECK(s.bad_arguments == 1);
  CHECK(s.unknown_stream == 2);
  CHECK(s.phonemes == 0);
  CHECK(s.controls == 0);
  const auto st = stream_stats(run.e);
  CHECK(st.controls_queued == 0);
  CHECK(st.phonemes_queued == 0);
  CHECK(max_abs_diff(run.sink.frames(0), ref) == 0.0);
}

TEST_CASE("OSC ingest bound to 127.0.0.1 does not receive a packet sent to another local address", "[osc_ingest]") {
  // Another local IPv4 address that is not loopback (an interface of this machine).
  std::string other;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) == 0) {
    for (ifaddrs* a = list; a && other.empty(); a = a->ifa_next) {
      if (!a->ifa_addr || a->ifa_addr->sa_family != AF_INET) continue;
      net::Endpoint ep;
      std::memcpy(&ep.addr, a->ifa_addr, sizeof(sockaddr_in));
      ep.len = sizeof(sockaddr_in);
      if (!ep.is_loopback()) other = ep.to_string();
    }
    freeifaddrs(list);
  }
  if (other.empty()) {
    WARN("no non-loopback IPv4 interface on this machine: test skipped");
    return;
  }
  const std::string host = other.substr(0, other.rfind(':'));
  OneStreamWithIngest run(16000, 0.1);
  run.start();
  std::array<std::byte, 64> buf{};
  net::OscWriter w(buf);
  w.begin_message("/jali/control/ja", "if"), w.add_int32(0), w.add_float32(0.5f), w.end_message();
  net::UdpSocket sock = net::UdpSocket::for_sending(AF_INET);
  sock.send_to(w.packet(), net::parse_endpoint(host + ":" + std::to_string(run.port)));
  std::this_thread::sleep_for(300ms);
  std::printf("\npacket to %s:%u: %llu packets received by the loopback listener\n", host.c_str(), run.port,
              static_cast<unsigned long long>(run.ingest.stats().packets));
  CHECK(run.ingest.stats().packets == 0);
  CHECK(stream_stats(run.e).controls_queued == 0);
  // The same packet to the listening address arrives (the one above was not lost by chance).
  sock.send_to(w.packet(), net::parse_endpoint("127.0.0.1:" + std::to_string(run.port)));
  REQUIRE(test::eventually([&] { return stream_stats(run.e).controls_applied == 1; }));
  // The listener counts a control after handing it to the stream, so the worker may apply it
  // first: read the ingest's count once the listener has stopped (its last count is then in).
  run.ingest.stop();
  CHECK(run.ingest.stats().controls == 1);
  run.e.stop();
}

TEST_CASE("OSC ingest refuses an address it cannot parse or bind, naming it", "[osc_ingest]") {
  OneStream run(16000, 0.1);
  engine::Engine& e = run.e;
  engine::OscIngestConfig bad;
  bad.listen = "127.0.0.1:70000";
  CHECK_THROWS_AS(engine::OscIngest(bad, e), InputError);
  engine::OscIngest first(any_port(), e);
  engine::OscIngestConfig same;
  same.listen = "127.0.0.1:" + std::to_string(first.port());
  try {
    engine::OscIngest second(same, e);
    FAIL("expected an InputError for a port in use");
  } catch (const InputError& err) {
    CHECK(std::string(err.what()).find(same.listen) != std::string::npos);
  }
  engine::OscIngestConfig zero = any_port();
  zero.queue_capacity = 0;
  CHECK_THROWS_AS(engine::OscIngest(zero, e), std::invalid_argument);
  // Defaults: the documented ingest port on loopback.
  CHECK(engine::OscIngestConfig{}.listen == "127.0.0.1:39571");
}

TEST_CASE("live control setters refuse values out of range and change nothing", "[osc_ingest]") {
  PipelineConfig pc;
  pc.sample_rate = 16000;
  pc.latency = 0.1;
  VoicePipeline p(pc);
  CHECK_FALSE(p.set_ja_override(1.5f));
  CHECK_FALSE(p.set_li_override(-0.1f));
  CHECK_FALSE(p.set_ja_override(std::nanf("")));
  CHECK(p.set_ja_override(std::nullopt));
  CHECK_FALSE(p.set_latency(-0.01));
  CHECK_FALSE(p.set_latency(10.5));
  CHECK(*p.latency() == 0.1);
  CHECK(p.set_latency(0.0));
  CHECK(*p.latency() == 0.0);
  PipelineConfig offline = pc;
  offline.latency.reset();
  VoicePipeline o(offline);
  CHECK_FALSE(o.set_latency(0.1));  // offline releases frames only when final; no look-ahead to set
  CHECK_FALSE(o.latency().has_value());

  // Through the engine: a rejected control is counted and the output is the control-free one.
  const int rate = 16000;
  const std::vector<float> silence(static_cast<std::size_t>(0.5 * rate), 0.0f);
  const std::vector<Frame> ref = reference_frames(silence, rate, 0.1, {});
  OneStream run(rate, 0.1);
  run.e.start();
  REQUIRE(run.e.input(0).push_control(engine::StreamControl::jaw(1.5f)));
  REQUIRE(run.e.input(0).push_control(engine::StreamControl::latency(-1.0)));
  REQUIRE(test::eventually([&] { return stream_stats(run.e).controls_rejected == 2; }));
  std::size_t pos = 0;
  run.finish_input(silence, pos);
  run.e.stop();
  CHECK(stream_stats(run.e).controls_applied == 0);
  CHECK(stream_stats(run.e).controls_queued == 2);
  CHECK(stream_stats(run.e).latency_seconds == Approx(0.1));
  const std::string line = engine::format_stats_line(stream_stats(run.e));
  CHECK(line.find("; controls 0 applied, 2 rejected, 0 dropped") != std::string::npos);
  CHECK(line.find("muted") == std::string::npos);
  CHECK(max_abs_diff(run.sink.frames(0), ref) == 0.0);
}

TEST_CASE("OSC ingest listens on IPv6 loopback when told to", "[osc_ingest]") {
  engine::OscIngestConfig c;
  c.listen = "[::1]:0";
  std::unique_ptr<OneStreamWithIngest> run;
  try {
    run = std::make_unique<OneStreamWithIngest>(16000, 0.1, c);
  } catch (const InputError& err) {
    WARN("no IPv6 loopback here (" << err.what() << "): test skipped");
    return;
  }
  CHECK(run->ingest.description() == "OSC ingest on [::1]:" + std::to_string(run->port));
  run->start();
  std::array<std::byte, 64> buf{};
  net::OscWriter w(buf);
  w.begin_message("/jali/control/mute", "iT"), w.add_int32(0), w.end_message();
  net::UdpSocket sock = net::UdpSocket::for_sending(AF_INET6);
  sock.send_to(w.packet(), net::parse_endpoint("[::1]:" + std::to_string(run->port)));
  REQUIRE(test::eventually([&] { return stream_stats(run->e).muted; }));
  // Counted by the listener after the hand-over (the worker may have applied it already).
  run->ingest.stop();
  CHECK(run->ingest.stats().controls == 1);
  run->e.stop();
}
