// A long file renders offline like its first minutes: the frame sampler's fixed pulse capacity
// holds what a few seconds of look-ahead need, and nothing more. Pushing a whole file's phonemes
// before its audio (what the offline render did) overflowed it from about two minutes on and
// garbled every later frame (viseme weights off by up to 1.0), silently.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "support/engine_test_support.h"
#include "runtime/pipeline/phonemes_ahead.h"

using namespace jali;
using namespace jali::test;

namespace {
constexpr int kCopies = 200;  // human_alsa_front_left: 1.48 s x 200 = 296 s, 2000+ phonemes

// Largest viseme difference between copy `k` and copy 1 at the same place in the utterance
// (copy 0 starts from silence, so copy 1 is the reference).
double copy_difference(const std::vector<Frame>& frames, double period, int k, double fps) {
  double worst = 0.0;
  for (const Frame& f : frames) {
    const double t = f.t.seconds - period;  // within copy 1
    if (t < 0.2 || t > period - 0.2) continue;
    const auto j = static_cast<std::size_t>(std::llround((f.t.seconds + (k - 1) * period) * fps));
    if (j >= frames.size()) continue;
    for (std::size_t v = 0; v < f.visemes.size(); ++v)
      worst = std::max(worst, std::fabs(double(frames[j].visemes[v]) - f.visemes[v]));
  }
  return worst;
}

// The utterance padded with silence to a whole number of 60 fps frames, so every copy's frames
// fall at the same places in it.
Utterance whole_frames_utterance() {
  Utterance one = load_utterance("human_alsa_front_left");
  const std::size_t frame = static_cast<std::size_t>(one.clip.sample_rate / 60);
  one.clip.samples.resize((one.clip.samples.size() + frame - 1) / frame * frame, 0.0f);
  return one;
}
}  // namespace

TEST_CASE("a five-minute file renders offline like its first copy, with no pulse dropped", "[render][long]") {
  const Utterance one = whole_frames_utterance();
  const Utterance u = repeat_utterance(one, kCopies);
  const double period = static_cast<double>(one.clip.samples.size()) / one.clip.sample_rate;
  RenderOptions o;
  o.stats = StatsMode::Running;
  const RenderResult r = render_aligned_speech(u.clip, u.speech, o);
  CHECK(r.counters.pulses_dropped == 0);
  CHECK(r.counters.phonemes_rejected == 0);
  REQUIRE(r.frames.size() > static_cast<std::size_t>(60.0 * period * (kCopies - 1)));
  // Viseme weights do not depend on the JA/LI statistics, and every copy's frames fall at the
  // same places: copies agree to float rounding (measured <= 6e-8; the overflow gave 1.0).
  for (int k : {2, 50, 120, 199}) {
    INFO("copy " << k);
    CHECK(copy_difference(r.frames, period, k, 60.0) < 1e-5);
  }
}

TEST_CASE("a frame sampler that runs out of room is counted, not silent", "[render][long]") {
  // The old way: the whole file's phonemes first, then the audio. The counter must show it.
  const Utterance one = whole_frames_utterance();
  const Utterance u = repeat_utterance(one, kCopies);
  PipelineConfig c;
  c.sample_rate = u.clip.sample_rate;
  c.latency = std::nullopt;
  VoicePipeline all_at_once(c);
  for (const PhonemeEvent& e : u.speech.phonemes) all_at_once.push_phoneme(e);
  VoicePipeline ahead(c);
  PhonemesAhead feed(ahead, u.speech.phonemes);
  std::array<Frame, 256> buf;
  const std::span<const float> audio(u.clip.samples);
  for (std::size_t i = 0; i < audio.size(); i += 4096) {
    const std::size_t n = std::min<std::size_t>(4096, audio.size() - i);
    all_at_once.push_audio(audio.subspan(i, n));
    feed.audio_until(static_cast<double>(i + n) / u.clip.sample_rate);
    ahead.push_audio(audio.subspan(i, n));
    while (all_at_once.pull_frames(buf) > 0) {
    }
    while (ahead.pull_frames(buf) > 0) {
    }
  }
  feed.all();
  all_at_once.finish();
  ahead.finish();
  while (all_at_once.pull_frames(buf) > 0) {
  }
  while (ahead.pull_frames(buf) > 0) {
  }
  CHECK(all_at_once.counters().pulses_dropped > 0);
  CHECK(ahead.counters().pulses_dropped == 0);
  CHECK(ahead.counters().frames == all_at_once.counters().frames);

  engine::StreamStats s;
  s.pulses_dropped = all_at_once.counters().pulses_dropped;
  CHECK(engine::format_stats_line(s).find("curve pulses dropped") != std::string::npos);
  s.pulses_dropped = 0;
  CHECK(engine::format_stats_line(s).find("curve pulses") == std::string::npos);
}

TEST_CASE("a stream given a whole long utterance's phonemes up front streams it like the offline render",
          "[render][long][engine]") {
  // A TTS character knows its line before it speaks and may send every phoneme at once. The
  // worker holds them until their audio is near, so the frame sampler never sees the whole line.
  const Utterance one = whole_frames_utterance();
  const Utterance u = repeat_utterance(one, 60);  // 89 s, ~680 phonemes: fits the ingest queue
  REQUIRE(u.speech.phonemes.size() < 1000);
  RenderOptions o;
  o.stats = StatsMode::Running;
  const RenderResult offline = render_aligned_speech(u.clip, u.speech, o);

  engine::Engine e(engine::EngineConfig{});
  sinks::MemorySink sink;
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = u.clip.sample_rate;
  sc.pipeline.stats = StatsMode::Running;
  sc.pipeline.latency = VoicePipeline(sc.pipeline).horizon();  // frames final: comparable with offline
  const auto id = e.add_stream(sc);
  e.add_sink(sink);
  const std::vector<std::uint64_t> at_once(u.speech.phonemes.size(), 0);  // all before the first block
  engine::ReplayStream rs = aligned_replay(e.input(id), u);
  rs.release_samples = at_once;
  engine::ReplayFeeder feeder({rs}, {});
  e.start();
  feeder.start();
  feeder.join();
  REQUIRE(e.wait_finished(std::chrono::seconds(120)));
  e.stop();
  const engine::StreamStats s = e.stats().streams[0];
  CHECK(s.pulses_dropped == 0);
  CHECK(s.phonemes_rejected == 0);
  CHECK(s.phonemes_dropped == 0);
  const std::vector<Frame> frames = sink.frames(static_cast<std::uint32_t>(id));
  REQUIRE(frames.size() == offline.frames.size());
  CHECK(max_abs_diff(frames, offline.frames) < 1e-6);
}
