// Real devices end to end: a real JACK client (JackPlayer, libjack) plays a corpus recording into
// the capture ports of PortAudioSource / RtAudioSource (open_capture, JACK dummy server, 48 kHz,
// 256-frame periods); the device callback feeds two engine streams (L = the model horizon and
// L = 40 ms) and the phonemes of the recording's TextGrid; frames go to a MemorySink. They must
// equal the frames of file replay (ReplayFeeder, as fast as possible) of the same recording.
//
// Why the comparison can be exact. A stream's frames are a function of (a) the samples at each
// stream index, (b) each phoneme and the stream index before which it is released; the worker
// cuts the audio at every phoneme and frame release point, so block sizes and thread timing do
// not enter (docs/engine.md). So the test makes (a) and (b) identical for live and replay:
//  (a) the player's first sample lands at capture index O. The replay plays the same stream
//      index by index: O samples of silence (what the dummy driver captures before the player
//      starts; with the calibration click of (b) in it), the file, then silence up to the live
//      stream's length. A tap on the device callback keeps the captured stream; O is measured as (first non-zero captured index) -
//      (first non-zero file index), and without xruns the captured stream must equal that
//      signal sample for sample (JACK moves floats untouched; see jack_capture_test.cpp).
//  (b) the phonemes must be queued before the audio reaches their release point, which for the
//      first phoneme is 60 ms into the file: too soon to wait for the audio and correlate. So O
//      is fixed in advance instead: the player starts in the first JACK cycle after the tap has
//      counted S samples (JackPlayer::play_when; the player runs before the clients it feeds)
//      and lands at O = S + the capture path's delay, measured just before with a one-period
//      click from a second player (0 for PortAudio, one period for RtAudio here; the click
//      stays in both signals). The phonemes are queued shifted by O before the file starts and
//      the measured O must equal it. Release sample of phoneme p = O + round((end(p) + aligner
//      lag) * rate), as ReplayFeeder computes for a file, given to the replay explicitly.
//
// Tolerance: |Δ| <= 1e-6 on every visemes/JA/LI/jaw value of every frame, same frame count and
// times (expected 0: same floats in, same cut points, same arithmetic; the margin only guards
// against a host API that converts samples). Block timing jitter cannot show: it changes when frames are emitted, never
// their values. With L = 40 ms the same holds (the late-phoneme path is deterministic too), and
// the live 40 ms stream is continuous (no step beyond the horizon stream's steepest or the slew
// limit) and as far from the horizon output (mean |Δ|) as replay at 40 ms is.
//
// Xruns (a loaded machine: the dummy server runs without real-time priority): JACK may then
// skip, repeat or tear periods, and the captured stream is no longer the file at O (often it
// still is: the xrun fell in silence; then everything above applies unchanged). When it is not:
// (1) replay of the captured stream itself (gaps as silence, as the engine analyses them) must
// still match every frame within the tolerance, with the same look-ahead cost: the engine
// computed live what replay computes; (2) against the file replay, every frame emitted before
// the first differing sample reached the engine (t_k + L < first difference) must match; later
// ones may differ (running JA/LI statistics carry any audio difference forward) and are counted
// and printed. A click lost to an xrun is sent again (up to 5 times).
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "support/jack_player.h"
#include "support/corpus_utterance.h"
#include "support/jack_server.h"
#include "runtime/audio/devices.h"
#include "runtime/formats/audio_file.h"
#include "runtime/engine/engine.h"
#include "runtime/engine/replay_feeder.h"
#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/wall_clock.h"
#include "runtime/sinks/memory_sink.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/pipeline/voice_pipeline.h"

using namespace jali;
using jali::test::JackPlayer;

namespace {

constexpr std::size_t kPeriod = 256;        // the dummy server's period (tools/scripts/jack-dummy.sh)
constexpr double kAlignerLag = 0.02;        // seconds after a phoneme's end that the aligner has it
constexpr double kSmallLatency = 0.04;      // the second stream's look-ahead
constexpr double kTolerance = 1e-6;
const char* const kUtterance = "human_alsa_front_left";  // the corpus' 48 kHz recording

// What the device callback delivered, by stream index (preallocated: the callback only copies).
// Samples the device lost (first_sample jumped) stay 0: the engine analyses gaps as silence.
struct CaptureTap {
  explicit CaptureTap(std::size_t capacity) : samples(capacity, 0.0f) {}
  std::vector<float> samples;
  std::atomic<std::uint64_t> end{0};  // one past the last delivered stream index
  std::atomic<std::int64_t> first_nonzero{-1};
  std::atomic<std::uint64_t> overflow_blocks{0};  // blocks beyond the capacity (must stay 0)
};

struct StreamPair {
  std::vector<Frame> horizon;  // L = the model horizon
  std::vector<Frame> small;    // L = kSmallLatency
  sinks::StreamCheck horizon_check, small_check;
  engine::StreamStats horizon_stats, small_stats;
};

engine::StreamConfig stream_config(int rate, double latency) {
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = rate;
  sc.pipeline.stats = StatsMode::Running;
  sc.pipeline.latency = latency;
  return sc;
}

double model_horizon(int rate) {
  engine::StreamConfig sc = stream_config(rate, 10.0);
  return VoicePipeline(sc.pipeline).horizon();
}

StreamPair collect(engine::Engine& e, const sinks::MemorySink& sink) {
  const engine::EngineStats stats = e.stats();
  return {sink.frames(0), sink.frames(1), sink.check(0), sink.check(1), stats.streams.at(0), stats.streams.at(1)};
}

// The reference: `signal` replayed as fast as possible into the same two streams, with the
// same phonemes released at the same stream indices.
StreamPair replay(std::span<const float> signal, int rate, double horizon, std::span<const PhonemeEvent> phonemes,
                  std::span<const std::uint64_t> release) {
  sinks::MemorySink sink;  // outlives the engine (whose destructor still writes to it)
  engine::Engine e;
  const auto h = e.add_stream(stream_config(rate, horizon));
  const auto s = e.add_stream(stream_config(rate, kSmallLatency));
  e.add_sink(sink);
  std::vector<engine::ReplayStream> streams{{&e.input(h), signal, phonemes, 0.0, release, {}},
                                            {&e.input(s), signal, phonemes, 0.0, release, {}}};
  engine::ReplayConfig rc;
  rc.block_frames = kPeriod;
  engine::ReplayFeeder feeder(std::move(streams), rc);
  e.start();
  feeder.start();
  feeder.join();
  REQUIRE(e.wait_finished(std::chrono::seconds(60)));
  e.stop();
  return collect(e, sink);
}

struct FrameDiff {
  double max = 0.0;
  double mean = 0.0;
  std::size_t compared = 0;
  std::size_t over_tolerance = 0;          // frames with some |Δ| > kTolerance
  std::size_t first_over = SIZE_MAX;       // index of the first of them
};

FrameDiff compare(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  FrameDiff d;
  d.compared = std::min(a.size(), b.size());
  double sum = 0.0;
  std::size_t values = 0;
  for (std::size_t k = 0; k < d.compared; ++k) {
    double worst = std::fabs(a[k].t.seconds - b[k].t.seconds);
    auto add = [&](float x, float y) {
      const double delta = std::fabs(double(x) - double(y));
      worst = std::max(worst, delta);
      sum += delta;
      ++values;
    };
    add(a[k].ja, b[k].ja);
    add(a[k].li, b[k].li);
    add(a[k].jaw, b[k].jaw);
    for (std::size_t v = 0; v < a[k].visemes.size(); ++v) add(a[k].visemes[v], b[k].visemes[v]);
    d.max = std::max(d.max, worst);
    if (worst > kTolerance) {
      ++d.over_tolerance;
      d.first_over = std::min(d.first_over, k);
    }
  }
  d.mean = values ? sum / static_cast<double>(values) : 0.0;
  return d;
}

double max_step(const std::vector<Frame>& f) {
  double m = 0.0;
  for (std::size_t k = 1; k < f.size(); ++k) {
    m = std::max({m, std::fabs(double(f[k].ja) - f[k - 1].ja), std::fabs(double(f[k].li) - f[k - 1].li),
                  std::fabs(double(f[k].jaw) - f[k - 1].jaw)});
    for (std::size_t v = 0; v < f[k].visemes.size(); ++v)
      m = std::max(m, std::fabs(double(f[k].visemes[v]) - f[k - 1].visemes[v]));
  }
  return m;
}

void print_diff(const char* backend, const char* what, const FrameDiff& d) {
  std::printf("%-9s %-34s frames %5zu  max|d| %.3g  mean|d| %.3g  over tolerance %zu\n", backend, what, d.compared,
              d.max, d.mean, d.over_tolerance);
}

void check_live_frames(audio::AudioBackend backend, const std::string& client_name) {
  if (jali::test::skip_without_jack()) return;
  const char* name = backend == audio::AudioBackend::PortAudio ? "portaudio" : "rtaudio";
  const jali::test::Utterance u = jali::test::load_utterance(kUtterance);
  const AudioClip& clip = u.clip;
  const AlignedSpeech& speech = u.speech;
  const int rate = clip.sample_rate;
  const auto file_first_nonzero = static_cast<std::size_t>(
      std::find_if(clip.samples.begin(), clip.samples.end(), [](float x) { return x != 0.0f; }) - clip.samples.begin());
  REQUIRE(file_first_nonzero < clip.samples.size());

  // Declared first, so it outlives the players (they poll tap.end) and the source (it writes here).
  CaptureTap tap(static_cast<std::size_t>(rate) * 60);
  JackPlayer player(clip.samples);
  REQUIRE(player.ok());
  REQUIRE(player.rate() == rate);
  const double horizon = model_horizon(rate);

  // The live engine: the same two streams as the replay.
  sinks::MemorySink sink;  // outlives the engine (whose destructor still writes to it)
  engine::Engine live;
  const auto h = live.add_stream(stream_config(rate, horizon));
  const auto s = live.add_stream(stream_config(rate, kSmallLatency));
  live.add_sink(sink);
  live.start();
  engine::StreamInput* in_h = &live.input(h);
  engine::StreamInput* in_s = &live.input(s);

  audio::CaptureConfig cfg;
  cfg.device = "system";  // the JACK server's capture device
  cfg.client_name = client_name;
  cfg.block_frames = kPeriod;
  std::unique_ptr<audio::AudioSource> source = audio::open_capture(backend, cfg);
  REQUIRE(source->sample_rate() == rate);

  source->start([&tap, in_h, in_s](std::span<const float> mono, std::uint64_t first, std::int64_t arrival) {
    in_h->push_audio(mono, first, arrival);
    in_s->push_audio(mono, first, arrival);
    if (first + mono.size() > tap.samples.size()) {
      tap.overflow_blocks.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    std::copy(mono.begin(), mono.end(), tap.samples.begin() + static_cast<long>(first));
    if (tap.first_nonzero.load(std::memory_order_relaxed) < 0)
      for (std::size_t i = 0; i < mono.size(); ++i)
        if (mono[i] != 0.0f) {
          tap.first_nonzero.store(static_cast<std::int64_t>(first + i), std::memory_order_relaxed);
          break;
        }
    tap.end.store(first + mono.size(), std::memory_order_release);
  });
  auto wait_until = [](auto done, std::chrono::seconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!done() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return done();
  };

  // Warm-up in periods, not wall time (a loaded dummy server runs slower than real time).
  REQUIRE(wait_until([&] { return source->stats().blocks >= 20; }, std::chrono::seconds(10)));
  REQUIRE(player.connect_to(client_name) == 2);
  rt::reset_realtime_counters();

  // The capture path's own delay, in periods (RtAudio's is one period longer than PortAudio's):
  // a one-period click from a second player, started at a known capture index, shows where it
  // lands. The click stays in the captured stream; the replay signal holds it too.
  // Under load JACK may skip the click's period (an xrun): then another click, a few times.
  std::vector<std::unique_ptr<JackPlayer>> clicks;  // kept connected (silent) to the end
  std::uint64_t click_at = 0;
  const std::uint64_t xruns_before_click = source->stats().xruns;
  for (int attempt = 0; attempt < 5 && tap.first_nonzero.load() < 0; ++attempt) {
    clicks.push_back(std::make_unique<JackPlayer>(std::vector<float>(kPeriod, 0.5f)));
    JackPlayer& click = *clicks.back();
    REQUIRE(click.ok());
    REQUIRE(click.connect_to(client_name) == 2);
    click_at = (tap.end.load(std::memory_order_acquire) / kPeriod + 4) * kPeriod;
    click.play_when(tap.end, click_at);
    wait_until([&] { return click.done() && tap.end.load() >= click_at + 16 * kPeriod; }, std::chrono::seconds(5));
  }
  REQUIRE(tap.first_nonzero.load() >= 0);
  const auto click_landed = static_cast<std::uint64_t>(tap.first_nonzero.load());
  REQUIRE(click_landed >= click_at);
  const std::uint64_t path_delay = click_landed - click_at;
  // Past the click (silence again), the tap looks for the file's first sample.
  REQUIRE(wait_until([&] { return tap.end.load() >= click_landed + 2 * kPeriod; }, std::chrono::seconds(5)));
  tap.first_nonzero.store(-1);
  INFO(name << ": click started at " << click_at << ", landed at " << click_landed << " (" << clicks.size()
            << " clicks)");
  if (source->stats().xruns == xruns_before_click) {  // else JACK may have skipped or torn periods
    CHECK(path_delay % kPeriod == 0);
    CHECK(path_delay <= 4 * kPeriod);
  }

  // The offset, fixed in advance (header comment, (b)): 8 periods from now, on the period grid.
  const std::uint64_t start_at = (tap.end.load(std::memory_order_acquire) / kPeriod + 8) * kPeriod;
  const std::uint64_t offset = start_at + path_delay;
  const double shift = static_cast<double>(offset) / rate;
  std::vector<PhonemeEvent> phonemes;
  std::vector<std::uint64_t> release;
  for (PhonemeEvent p : speech.phonemes) {
    const auto r = static_cast<std::uint64_t>(std::llround(std::max(0.0, (p.end.seconds + kAlignerLag) * rate)));
    release.push_back(offset + std::max(r, release.empty() ? 0 : release.back() - offset));
    p.start = MediaTime(p.start.seconds + shift);
    p.end = MediaTime(p.end.seconds + shift);
    phonemes.push_back(p);
  }
  for (std::size_t i = 0; i < phonemes.size(); ++i) {
    REQUIRE(in_h->push_phoneme(phonemes[i], release[i]));
    REQUIRE(in_s->push_phoneme(phonemes[i], release[i]));
  }
  const std::uint64_t queued_at = tap.end.load(std::memory_order_acquire);
  player.play_when(tap.end, start_at);
  REQUIRE(wait_until([&] { return player.done(); }, std::chrono::seconds(30)));
  // The tail: 40 more periods, so the file's last period has passed every buffer on the way.
  const std::uint64_t blocks_at_end = source->stats().blocks;
  REQUIRE(wait_until([&] { return source->stats().blocks >= blocks_at_end + 40; }, std::chrono::seconds(5)));
  const rt::RealtimeCounters realtime = rt::realtime_counters();
  source->stop();
  const audio::SourceStats device = source->stats();
  in_h->end_of_input(rt::steady_now_ns());
  in_s->end_of_input(rt::steady_now_ns());
  REQUIRE(live.wait_finished(std::chrono::seconds(30)));
  live.stop();
  const StreamPair got = collect(live, sink);

  // (a) Where the file landed, and the captured stream.
  const std::size_t length = tap.end.load(std::memory_order_acquire);
  REQUIRE(tap.overflow_blocks.load() == 0);
  const std::int64_t first_nonzero = tap.first_nonzero.load();
  REQUIRE(first_nonzero >= static_cast<std::int64_t>(file_first_nonzero));
  const auto measured_offset = static_cast<std::uint64_t>(first_nonzero) - file_first_nonzero;
  INFO(name << ": offset fixed " << offset << ", measured " << measured_offset << "; phonemes queued at capture index "
            << queued_at << "; xruns " << device.xruns);
  CHECK(queued_at < release.front());  // before the first release point: none was late
  REQUIRE(offset + clip.samples.size() <= length);
  REQUIRE(click_landed + kPeriod <= offset);
  std::vector<float> file_signal(length, 0.0f);
  std::fill_n(file_signal.begin() + static_cast<long>(click_landed), kPeriod, 0.5f);
  std::copy(clip.samples.begin(), clip.samples.end(), file_signal.begin() + static_cast<long>(offset));
  const std::span<const float> captured(tap.samples.data(), length);
  const auto mismatch = std::mismatch(captured.begin(), captured.end(), file_signal.begin());
  const std::size_t first_difference = static_cast<std::size_t>(mismatch.first - captured.begin());

  const StreamPair ref = replay(file_signal, rate, horizon, phonemes, release);
  const FrameDiff dh = compare(got.horizon, ref.horizon);
  const FrameDiff ds = compare(got.small, ref.small);
  const FrameDiff small_vs_h_live = compare(got.small, ref.horizon);
  const FrameDiff small_vs_h_replay = compare(ref.small, ref.horizon);
  const double live_step = max_step(got.small), horizon_step = max_step(ref.horizon);

  std::printf("\n%s: capture path delay %llu samples; ", name, static_cast<unsigned long long>(path_delay));
  std::printf("%zu samples captured, file at %llu (fixed %llu), horizon %.3f s, xruns %llu, gap frames %llu, "
              "first sample differing from the file signal: %s\n",
              length, static_cast<unsigned long long>(measured_offset), static_cast<unsigned long long>(offset),
              horizon, static_cast<unsigned long long>(device.xruns),
              static_cast<unsigned long long>(device.gap_frames),
              first_difference == length ? "none" : std::to_string(first_difference).c_str());
  print_diff(name, "live vs replay, L = horizon", dh);
  print_diff(name, "live vs replay, L = 40 ms", ds);
  print_diff(name, "live 40 ms vs replay horizon", small_vs_h_live);
  print_diff(name, "replay 40 ms vs replay horizon", small_vs_h_replay);
  std::printf("%-9s drops: audio blocks %llu+%llu, phonemes %llu+%llu, frames %llu+%llu; late phonemes %llu/%llu "
              "(replay %llu/%llu); max step live 40 ms %.4f, replay horizon %.4f\n",
              name, static_cast<unsigned long long>(got.horizon_stats.audio_blocks_dropped),
              static_cast<unsigned long long>(got.small_stats.audio_blocks_dropped),
              static_cast<unsigned long long>(got.horizon_stats.phonemes_dropped),
              static_cast<unsigned long long>(got.small_stats.phonemes_dropped),
              static_cast<unsigned long long>(got.horizon_stats.frames_dropped),
              static_cast<unsigned long long>(got.small_stats.frames_dropped),
              static_cast<unsigned long long>(got.horizon_stats.phonemes_late),
              static_cast<unsigned long long>(got.small_stats.phonemes_late),
              static_cast<unsigned long long>(ref.horizon_stats.phonemes_late),
              static_cast<unsigned long long>(ref.small_stats.phonemes_late), live_step, horizon_step);

  // Nothing lost or refused on the way, and every frame valid.
  for (const engine::StreamStats* st : {&got.horizon_stats, &got.small_stats}) {
    CHECK(st->audio_blocks_dropped == 0);
    CHECK(st->phonemes_dropped == 0);
    CHECK(st->frames_dropped == 0);
    CHECK(st->phonemes_rejected == 0);
    CHECK(st->phonemes_accepted == phonemes.size());
  }
  for (const sinks::StreamCheck* c : {&got.horizon_check, &got.small_check}) {
    CHECK(c->index_breaks == 0);
    CHECK(c->invalid_values == 0);
  }
  CHECK(got.horizon.size() == ref.horizon.size());
  CHECK(got.small.size() == ref.small.size());
  CHECK(got.horizon_stats.phonemes_late == ref.horizon_stats.phonemes_late);
  CHECK(got.small_stats.phonemes_late == ref.small_stats.phonemes_late);
  // The capture callback and the engine's audio pushes, after warm-up: real-time safe.
  CHECK(realtime.scopes >= 40);
  CHECK(realtime.allocations == 0);
  CHECK(realtime.frees == 0);
  CHECK(realtime.locks == 0);
  // Continuity at 40 ms.
  const PipelineConfig defaults;
  CHECK(live_step <= std::max(horizon_step, defaults.max_slew_per_second / defaults.fps) + kTolerance);

  const bool file_intact = first_difference == length;  // the captured stream is the file signal
  if (device.xruns == 0) {
    CHECK(file_intact);
    CHECK(measured_offset == offset);
    CHECK(device.gap_frames == 0);
  }
  if (file_intact) {
    CHECK(dh.max <= kTolerance);
    CHECK(ds.max <= kTolerance);
    // The look-ahead costs live exactly what it costs in replay.
    CHECK(std::fabs(small_vs_h_live.mean - small_vs_h_replay.mean) <= kTolerance);
  } else {
    WARN(name << ": the JACK server reported " << device.xruns
              << " xruns (machine under load) and the captured stream differs from the file signal: frames "
                 "compared against replay of the captured stream, and against the file only up to the first "
                 "differing sample");
    const StreamPair same_audio = replay(captured, rate, horizon, phonemes, release);
    const FrameDiff ch = compare(got.horizon, same_audio.horizon);
    const FrameDiff cs = compare(got.small, same_audio.small);
    const FrameDiff cost_live = compare(got.small, same_audio.horizon);
    const FrameDiff cost_replay = compare(same_audio.small, same_audio.horizon);
    print_diff(name, "live vs replay of capture, horizon", ch);
    print_diff(name, "live vs replay of capture, 40 ms", cs);
    CHECK(ch.max <= kTolerance);
    CHECK(cs.max <= kTolerance);
    CHECK(got.horizon.size() == same_audio.horizon.size());
    CHECK(got.small.size() == same_audio.small.size());
    CHECK(std::fabs(cost_live.mean - cost_replay.mean) <= kTolerance);
    // A frame emitted before the first differing sample reached the engine cannot depend on it.
    const double t_diff = static_cast<double>(first_difference) / rate;
    auto unaffected = [&](const FrameDiff& d, double latency) {
      return d.first_over == SIZE_MAX || static_cast<double>(d.first_over) / defaults.fps + latency >= t_diff - 1.0 / rate;
    };
    CHECK(unaffected(dh, horizon));
    CHECK(unaffected(ds, kSmallLatency));
  }
}

}  // namespace

TEST_CASE("PortAudio (JACK): live frames from a JACK client's playback equal the file-replay frames",
          "[audio][jack][portaudio][frames]") {
  check_live_frames(audio::AudioBackend::PortAudio, "jali_pa_frames");
}

TEST_CASE("RtAudio (JACK): live frames from a JACK client's playback equal the file-replay frames",
          "[audio][jack][rtaudio][frames]") {
  check_live_frames(audio::AudioBackend::RtAudio, "jali_rt_frames");
}
