// The streaming engine against the offline render: equal with a look-ahead of at least the
// model horizon, gracefully worse (continuous, closer as L grows) with less; deterministic
// whatever the block size, worker count and pacing.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "support/engine_test_support.h"

using namespace jali;
using namespace jali::test;

TEST_CASE("stream with L >= horizon and no aligner lag equals the offline render on every corpus utterance",
          "[engine][equivalence]") {
  for (const std::string& name : corpus_names()) {
    INFO(name);
    const Utterance u = load_utterance(name);
    const std::vector<Frame> offline = offline_frames(u);
    RunOptions o;
    o.latency = -1.0;  // exactly the horizon
    const EngineRun run = run_engine(u, o);
    REQUIRE(run.frames[0].size() == offline.size());
    CHECK(max_abs_diff(run.frames[0], offline) <= 1e-6);
    const auto& s = run.stats.streams[0];
    CHECK(s.finished);
    CHECK(s.frames == offline.size());
    CHECK(s.audio_blocks_dropped == 0);
    CHECK(s.phonemes_dropped == 0);
    CHECK(s.phonemes_rejected == 0);
    CHECK(s.phonemes_late == 0);
    CHECK(s.gaps == 0);
    CHECK(run.checks[0].index_breaks == 0);
    CHECK(run.checks[0].invalid_values == 0);
  }
}

TEST_CASE("stream output does not depend on the block size", "[engine][equivalence]") {
  const Utterance u = load_utterance("espeak_bilabial");
  const std::vector<Frame> offline = offline_frames(u);
  for (std::size_t block : {1u, 7u, 64u, 1000u, 4096u}) {
    INFO("block " << block);
    RunOptions o;
    o.latency = -1.0;
    o.block = block;
    const EngineRun run = run_engine(u, o);
    CHECK(max_abs_diff(run.frames[0], offline) <= 1e-6);
  }
}

TEST_CASE("smaller look-ahead degrades gracefully: continuous, and closer to offline as L grows",
          "[engine][latency]") {
  const std::vector<double> latencies_ms{0, 20, 40, 80};
  std::vector<double> mean_diff(latencies_ms.size(), 0.0);
  std::vector<double> worst_step(latencies_ms.size(), 0.0);
  double offline_step = 0.0;
  const auto names = corpus_names();
  std::printf("\nlook-ahead L vs offline render (mean |delta| over all channels; max frame-to-frame step)\n");
  std::printf("%-24s", "utterance");
  for (double l : latencies_ms) std::printf("   L=%3.0f mean/step", l);
  std::printf("   offline step\n");
  for (const std::string& name : names) {
    const Utterance u = load_utterance(name);
    const std::vector<Frame> offline = offline_frames(u);
    const double off_step = max_step(offline);
    offline_step = std::max(offline_step, off_step);
    std::printf("%-24s", name.c_str());
    for (std::size_t i = 0; i < latencies_ms.size(); ++i) {
      RunOptions o;
      o.latency = latencies_ms[i] / 1000.0;
      const EngineRun run = run_engine(u, o);
      REQUIRE(run.frames[0].size() == offline.size());
      CHECK(run.checks[0].invalid_values == 0);
      CHECK(run.checks[0].index_breaks == 0);
      const double d = mean_abs_diff(run.frames[0], offline);
      const double step = max_step(run.frames[0]);
      mean_diff[i] += d / static_cast<double>(names.size());
      worst_step[i] = std::max(worst_step[i], step);
      std::printf("   %9.5f/%6.3f ", d, step);
    }
    std::printf("   %6.3f\n", off_step);
  }
  std::printf("%-24s", "mean over corpus");
  for (std::size_t i = 0; i < latencies_ms.size(); ++i) std::printf("   %9.5f/%6.3f ", mean_diff[i], worst_step[i]);
  std::printf("   %6.3f\n", offline_step);
  // Closer to offline as L grows (monotone over the corpus), and strictly closer from 0 to 80 ms.
  for (std::size_t i = 1; i < latencies_ms.size(); ++i) CHECK(mean_diff[i] <= mean_diff[i - 1] + 1e-9);
  CHECK(mean_diff.back() < mean_diff.front());
  // Continuous: no frame-to-frame step beyond the offline curves' own steepest one or the
  // pipeline's continuity limit (PipelineConfig::max_slew_per_second per frame), whichever is
  // larger: a late phoneme shortens an onset, it never makes the face jump.
  const PipelineConfig defaults;
  const double slew_step = defaults.max_slew_per_second / defaults.fps;
  for (std::size_t i = 0; i < latencies_ms.size(); ++i)
    CHECK(worst_step[i] <= std::max(offline_step, slew_step) + 1e-6);
}

TEST_CASE("many streams on several workers each produce exactly the single-stream output",
          "[engine][workers]") {
  const Utterance u = load_utterance("festival_slt_question");
  RunOptions single;
  single.latency = 0.04;
  const EngineRun one = run_engine(u, single);
  RunOptions many = single;
  many.streams = 12;
  many.workers = 3;
  many.block = 160;
  const EngineRun run = run_engine(u, many);
  for (int s = 0; s < many.streams; ++s) {
    INFO("stream " << s);
    CHECK(run.frames[static_cast<std::size_t>(s)].size() == one.frames[0].size());
    CHECK(max_abs_diff(run.frames[static_cast<std::size_t>(s)], one.frames[0]) == 0.0);
    CHECK(run.stats.streams[static_cast<std::size_t>(s)].worker == s % 3);
    for (const Frame& f : run.frames[static_cast<std::size_t>(s)]) REQUIRE(f.stream == static_cast<std::uint32_t>(s));
  }
  CHECK(run.stats.total().frames == one.frames[0].size() * 12);
}

TEST_CASE("real-time replay gives the same frames as as-fast-as-possible, with measured latencies",
          "[engine][realtime-pacing]") {
  const Utterance u = load_utterance("human_alsa_front_left");
  RunOptions fast;
  fast.latency = 0.02;
  fast.aligner_lag = 0.05;
  const EngineRun a = run_engine(u, fast);
  RunOptions rt = fast;
  rt.realtime = true;
  const auto t0 = std::chrono::steady_clock::now();
  const EngineRun b = run_engine(u, rt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(wall >= u.clip.duration_seconds() * 0.95);  // it really was paced
  CHECK(max_abs_diff(a.frames[0], b.frames[0]) == 0.0);
  for (const Frame& f : b.frames[0]) {
    REQUIRE(f.audio_arrival_ns > 0);
    REQUIRE(f.emit_ns >= f.audio_arrival_ns);
  }
  const auto& s = b.stats.streams[0];
  CHECK(s.latency_max_ns > 0);
  CHECK(s.latency_p99_ns >= s.latency_p50_ns);
  std::printf("\nreal-time replay, %s: %llu frames, latency mean %.3f ms p99 %.3f ms max %.3f ms, %llu deadline misses\n",
              u.name.c_str(), static_cast<unsigned long long>(s.frames), s.latency_mean_ns * 1e-6,
              s.latency_p99_ns * 1e-6, s.latency_max_ns * 1e-6, static_cast<unsigned long long>(s.deadline_misses));
}

TEST_CASE("real-time replay: unstaggered devices push every stream's block at one instant, staggered ones do not, "
          "with the same frames", "[engine][realtime-pacing]") {
  const Utterance u = load_utterance("festival_slt_question");
  RunOptions one_device;
  one_device.latency = 0.02;
  one_device.realtime = true;
  one_device.streams = 4;
  one_device.workers = 2;
  one_device.stagger = 0.0;
  RunOptions spread = one_device;
  spread.stagger = 0.05;  // stream i starts 12.5 ms after stream i - 1
  for (const RunOptions& options : {one_device, spread}) {
    INFO("stagger " << options.stagger << " s");
    const EngineRun run = run_engine(u, options);
    std::size_t frames = 0, same_instant = 0;
    for (int i = 1; i < options.streams; ++i) {
      CHECK(max_abs_diff(run.frames[0], run.frames[static_cast<std::size_t>(i)]) == 0.0);
      REQUIRE(run.frames[static_cast<std::size_t>(i)].size() == run.frames[0].size());
      // The frames the end of input flushes carry each stream's own end stamp (a clock read per
      // stream): only those released by audio blocks are compared.
      const std::int64_t end_stamp = run.frames[0].back().audio_arrival_ns;
      for (std::size_t k = 0; k < run.frames[0].size(); ++k) {
        if (run.frames[0][k].audio_arrival_ns == end_stamp) continue;
        ++frames;
        if (run.frames[static_cast<std::size_t>(i)][k].audio_arrival_ns == run.frames[0][k].audio_arrival_ns) ++same_instant;
      }
    }
    REQUIRE(frames > 0);
    // One device: one wake pushes every stream's block, all with that wake's stamp. Staggered by
    // 12.5 ms a stream, only a wake held up for as long could push two streams' blocks together.
    if (options.stagger == 0.0)
      CHECK(same_instant == frames);
    else
      CHECK(same_instant < frames / 2);
  }
}

TEST_CASE("in real time a stream is served when a block releases a frame, not for every block, with the same frames",
          "[engine][realtime-pacing]") {
  // 256-sample blocks at 48 kHz and 60 fps: 3.1 blocks per frame. The blocks between two
  // frames wait in the ring and are analysed together one block before the next frame is due;
  // the block that releases it is analysed alone.
  const Utterance u = load_utterance("human_alsa_front_left");
  REQUIRE(u.clip.sample_rate == 48000);
  RunOptions fast;
  fast.latency = 0.04;
  const EngineRun a = run_engine(u, fast);
  RunOptions rt = fast;
  rt.realtime = true;
  const EngineRun b = run_engine(u, rt);
  CHECK(max_abs_diff(a.frames[0], b.frames[0]) == 0.0);
  const auto& s = b.stats.streams[0];
  const double blocks = std::ceil(static_cast<double>(u.clip.samples.size()) / 256.0);
  REQUIRE(b.loads.size() == 1);
  const double services = static_cast<double>(b.loads[0].services);
  std::printf("\nreal time, %s: %.0f blocks, %llu frames, %.0f services, %llu deadline misses\n", u.name.c_str(),
              blocks, static_cast<unsigned long long>(s.frames), services,
              static_cast<unsigned long long>(s.deadline_misses));
  // Two services per frame, one per phoneme hand-over (it rings too) and a few for the start
  // and the end; not one per block.
  CHECK(services <= static_cast<double>(2 * s.frames + u.speech.phonemes.size()) + 8);
  CHECK(services < 0.8 * blocks);
  // Each frame still leaves with the block that released it.
  for (const Frame& f : b.frames[0]) REQUIRE(f.emit_ns >= f.audio_arrival_ns);
  CHECK(s.latency_p50_ns < 2'000'000);
}

TEST_CASE("real-time replay on a feeder tick, with real-time workers, gives the as-fast-as-possible frames",
          "[engine][realtime-pacing]") {
  // Many simulated devices are served on a tick (one feeder wake pushes every block due), the
  // workers and feeder run SCHED_FIFO where the system allows it: neither may change a frame.
  const Utterance u = load_utterance("festival_slt_question");
  RunOptions fast;
  fast.latency = 0.04;
  fast.streams = 6;
  fast.workers = 2;
  const EngineRun a = run_engine(u, fast);
  RunOptions rt = fast;
  rt.realtime = true;
  rt.feeder_tick = 0.003;
  rt.priority = 40;
  const EngineRun b = run_engine(u, rt);
  std::printf("\nreal-time replay on a 3 ms tick, 6 streams on 2 workers: threads %s\n", b.scheduling.c_str());
  for (int s = 0; s < fast.streams; ++s) {
    CHECK(max_abs_diff(a.frames[s], b.frames[s]) == 0.0);
    CHECK(b.checks[s].index_breaks == 0);
    for (const Frame& f : b.frames[s]) REQUIRE(f.emit_ns >= f.audio_arrival_ns);
  }
  const auto total = b.stats.total();
  CHECK(total.audio_blocks_dropped == 0);
  CHECK(total.frames_dropped == 0);
}

TEST_CASE("a real-time priority the system refuses leaves every engine thread at normal priority, and says why",
          "[engine][scheduling]") {
  // 150 is outside SCHED_FIFO's 1..99: refused like a missing permission would be.
  engine::EngineConfig ec;
  ec.realtime_priority = 150;
  sinks::MemorySink sink;
  engine::Engine e(ec);
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = 16000;
  sc.pipeline.latency = 0.02;
  e.add_stream(sc);
  e.add_sink(sink);
  e.start();
  CHECK(e.scheduling().rfind("normal (", 0) == 0);
  CHECK(e.scheduling().find("1..99") != std::string::npos);
  e.input(0).end_of_input(0);
  CHECK(e.wait_finished(std::chrono::seconds(10)));
  e.stop();
  CHECK(sink.closed());

  engine::EngineConfig normal;
  engine::Engine plain(normal);
  plain.start();
  CHECK(plain.scheduling() == "normal");
}

TEST_CASE("seconds of audio queued at once reach the sink whole: a long service rings the sink as it goes",
          "[engine][sinks]") {
  // 40 s handed over in one go (a TTS line rendered ahead, a stream after a long stall) is one
  // service of 2400 frames, more than the sink queue's 1024: rung only at the end of the pass,
  // the queue would overflow and drop.
  const Utterance u = load_utterance("human_alsa_front_left");
  engine::Engine e;
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = u.clip.sample_rate;
  sc.pipeline.latency = 0.04;
  sc.ring_seconds = 45.0;
  const auto id = e.add_stream(sc);
  sinks::MemorySink sink(false);
  e.add_sink(sink);
  std::uint64_t at = 0;
  push_tiled(e.input(id), u, at, static_cast<std::size_t>(40.0 * u.clip.sample_rate));
  e.input(id).end_of_input(rt::steady_now_ns());
  e.start();  // everything is in flight when the worker first looks: one service
  REQUIRE(e.wait_finished(std::chrono::seconds(120)));
  e.stop();
  const engine::StreamStats s = e.stats().streams[0];
  CHECK(s.frames == 2400);
  CHECK(s.frames_dropped == 0);
  CHECK(sink.check(id).frames == 2400);
  CHECK(sink.check(id).index_breaks == 0);
}
