// Work stealing: when a worker cannot take its streams (here: it is deep in one long service, as
// if its CPU were held), its peer services them. The frames must be the same as without help,
// complete, and in order at the sink, although two workers queued them.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

#include "support/engine_test_support.h"
#include "runtime/pipeline/phonemes_ahead.h"
#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/wall_clock.h"

using namespace jali;
using namespace jali::test;

namespace {

struct StealingRun {
  std::vector<std::vector<Frame>> frames;  // per light stream
  std::vector<sinks::StreamCheck> checks;
  std::vector<engine::WorkerLoad> loads;
  engine::EngineStats stats;
  rt::RealtimeCounters realtime;  // inside real-time scopes after the first frames
};

// latency < 0: the model's horizon (the frames then equal the offline render).
engine::StreamConfig stream_on(const Utterance& u, int worker, double ring_seconds, double latency = -1.0) {
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = u.clip.sample_rate;
  sc.pipeline.fps = 60.0;
  sc.pipeline.stats = StatsMode::Running;
  sc.pipeline.latency = latency < 0.0 ? VoicePipeline(sc.pipeline).horizon() : latency;
  sc.worker = worker;
  sc.ring_seconds = ring_seconds;
  return sc;
}

engine::EngineConfig two_workers(double steal_after_seconds) {
  engine::EngineConfig ec;
  ec.workers = 2;
  ec.steal_after_seconds = steal_after_seconds;
  return ec;
}

// The stream's frames at the sink equal `expected`, arrived in order (whichever worker queued
// them), and none was dropped.
void check_frames(const sinks::MemorySink& sink, engine::Engine& e, engine::StreamId id,
                  const std::vector<Frame>& expected) {
  const std::vector<Frame>& got = sink.frames(id);
  CHECK(got.size() == expected.size());
  CHECK(max_abs_diff(got, expected) <= 1e-6);
  CHECK(sink.check(id).index_breaks == 0);
  CHECK(e.stats().streams[id].frames_dropped == 0);
}

// Adds the sink, starts the engine and a real-time feeder of `replay`.
std::unique_ptr<engine::ReplayFeeder> start_realtime(engine::Engine& e, sinks::MemorySink& sink,
                                                     std::vector<engine::ReplayStream> replay) {
  e.add_sink(sink);
  engine::ReplayConfig rc;
  rc.realtime = true;
  auto feeder = std::make_unique<engine::ReplayFeeder>(std::move(replay), rc);
  e.start();
  feeder->start();
  return feeder;
}

// Two workers. Stream 0 (worker 0) gets bursts of seconds of audio at once: worker 0 then spends
// milliseconds in one service. Streams 1 (worker 1) and 2, 3 (worker 0) play `u` in real time.
StealingRun run_with_heavy_neighbour(const Utterance& u, double steal_after_seconds) {
  sinks::MemorySink sink;
  engine::Engine e(two_workers(steal_after_seconds));
  constexpr double kBurstSeconds = 12.0;
  constexpr int kBursts = 6;
  const auto heavy = e.add_stream(stream_on(u, 0, kBurstSeconds * kBursts + 1.0));
  std::vector<engine::ReplayStream> replay;
  // Rings of 20 s: without help, worker 0 leaves its light streams waiting through every burst
  // (seconds in a sanitizer build), and a full ring would drop their audio.
  for (int worker : {1, 0, 0}) replay.push_back(aligned_replay(e.input(e.add_stream(stream_on(u, worker, 20.0))), u));
  const auto feeder = start_realtime(e, sink, std::move(replay));
  // The bursts, spread over the light streams' playing time: the utterance again and again.
  const auto burst_frames = static_cast<std::size_t>(kBurstSeconds * u.clip.sample_rate);
  const double play_seconds = static_cast<double>(u.clip.samples.size()) / u.clip.sample_rate;
  std::uint64_t first = 0;
  for (int b = 0; b < kBursts; ++b) {
    std::this_thread::sleep_for(std::chrono::duration<double>(0.8 * play_seconds / kBursts));
    if (b == 0) rt::reset_realtime_counters();  // warmed up: every stream has given frames
    push_tiled(e.input(heavy), u, first, burst_frames);
  }
  e.input(heavy).end_of_input(rt::steady_now_ns());
  feeder->join();
  REQUIRE(e.wait_finished(std::chrono::seconds(120)));
  StealingRun run;
  run.realtime = rt::realtime_counters();  // before stop(), which finishes off the real-time scope
  e.stop();
  run.stats = e.stats();
  run.loads = e.worker_loads();
  for (std::uint32_t id = 1; id <= 3; ++id) {
    run.frames.push_back(sink.frames(id));
    run.checks.push_back(sink.check(id));
  }
  return run;
}

}  // namespace

TEST_CASE("work stealing: a worker stuck in a long service has its streams served by its peer, "
          "unchanged and in order", "[engine][stealing]") {
  REQUIRE((rt::installed_probes() & rt::kAllocationProbe) != 0);
  REQUIRE((rt::installed_probes() & rt::kLockProbe) != 0);
  const Utterance u = load_utterance("human_alsa_front_left");
  const std::vector<Frame> offline = offline_frames(u);
  for (const double steal_after : {0.0005, 0.0}) {
    INFO("steal after " << steal_after << " s");
    const StealingRun run = run_with_heavy_neighbour(u, steal_after);
    for (std::size_t i = 0; i < run.frames.size(); ++i) {
      INFO("light stream " << i + 1);
      CHECK(run.frames[i].size() == offline.size());
      CHECK(max_abs_diff(run.frames[i], offline) <= 1e-6);
      CHECK(run.checks[i].index_breaks == 0);  // in order at the sink, whoever queued them
      CHECK(run.checks[i].invalid_values == 0);
      CHECK(run.stats.streams[i + 1].frames_dropped == 0);
      CHECK(run.stats.streams[i + 1].audio_blocks_dropped == 0);
    }
    CHECK(run.stats.streams[0].audio_blocks_dropped == 0);
    // Helping, being helped and putting off are real-time code like the rest of a pass.
    CHECK(run.realtime.scopes > 0);
    CHECK(run.realtime.allocations == 0);
    CHECK(run.realtime.frees == 0);
    CHECK(run.realtime.locks == 0);
    const std::uint64_t helped = run.loads[0].helped_services + run.loads[1].helped_services;
    std::printf("work stealing after %.1f ms: %llu services helped, %llu put off\n", steal_after * 1e3,
                static_cast<unsigned long long>(helped),
                static_cast<unsigned long long>(run.loads[0].deferred_services + run.loads[1].deferred_services));
    if (steal_after > 0.0) {
      // Worker 1 serviced streams of worker 0 while worker 0 was in the heavy stream's bursts.
      CHECK(run.loads[1].helped_services > 0);
    } else {
      CHECK(helped == 0);
      CHECK(run.loads[0].deferred_services + run.loads[1].deferred_services == 0);
    }
  }
}

TEST_CASE("work stealing: a stream its owner finds on the helper is put off, then served with its frames unchanged",
          "[engine][stealing]") {
  // Worker 0 owns H and A. H's burst holds worker 0; A's burst, right after, waits and is taken
  // over by worker 1, which then spends milliseconds on it. Meanwhile worker 0 is done with H
  // and takes A's next small blocks while worker 1 still holds A: it must put them off (mark
  // again, retry) and never service A beside the helper. Worker 1 is kept awake by L.
  const Utterance u = load_utterance("human_alsa_front_left");
  sinks::MemorySink sink;
  engine::EngineConfig ec = two_workers(engine::EngineConfig{}.steal_after_seconds);  // the default threshold
  // A's burst comes out of one service as 2160 frames at once, more than a sink queue of the
  // default size (1024 frames) holds: the sink thread must take them while the helper makes
  // them, and one kept off its CPU for ~20 ms (a loaded host, or a platform stall:
  // docs/engine.md) lost 95 of A's frames, dropped and counted as documented. What is checked
  // here is the put-off path, not the sinks' back-pressure: the queue holds all of A's frames.
  ec.sink_queue_seconds = 60.0;
  engine::Engine e(ec);
  // A's bursts are three times H's: worker 1, having taken A over during H's burst, is still on
  // it well after worker 0 is done with H and comes back for A's small blocks.
  const engine::StreamConfig sc = stream_on(u, 0, 120.0);
  const auto heavy = e.add_stream(sc);
  const auto a = e.add_stream(sc);
  const auto feeder = start_realtime(e, sink, {aligned_replay(e.input(e.add_stream(stream_on(u, 1, 20.0))), u)});

  const auto h_burst = static_cast<std::size_t>(12.0 * u.clip.sample_rate);
  const auto a_burst = 3 * h_burst;
  std::vector<float> a_audio;  // everything A was given, for the reference
  std::uint64_t heavy_at = 0, a_at = 0;
  for (int round = 0; round < 3; ++round) {
    // Both bursts are tiled before H's is pushed, so that A's follows 1 ms after it. Tiling A's
    // 36 s in between took about as long as worker 0's service of H (10-30 ms here): worker 0 was
    // then at times done with H before A came, served A itself and nobody helped (~2 % of runs).
    const std::vector<float> h_block = tiled(u, heavy_at, h_burst);
    const std::vector<float> a_block = tiled(u, a_at, a_burst);
    push_block(e.input(heavy), h_block, heavy_at);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    push_block(e.input(a), a_block, a_at);
    a_audio.insert(a_audio.end(), a_block.begin(), a_block.end());
    for (int i = 0; i < 60; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      push_tiled(e.input(a), u, a_at, 256, &a_audio);
    }
  }
  e.input(heavy).end_of_input(rt::steady_now_ns());
  e.input(a).end_of_input(rt::steady_now_ns());
  feeder->join();
  REQUIRE(e.wait_finished(std::chrono::seconds(300)));
  e.stop();

  VoicePipeline reference(sc.pipeline);
  std::vector<Frame> expected;
  stream_complete(reference, a_audio, u.clip.sample_rate, {}, 4096, expected);
  check_frames(sink, e, a, expected);
  const auto loads = e.worker_loads();
  std::printf("owner put off %llu services, helper helped %llu\n",
              static_cast<unsigned long long>(loads[0].deferred_services),
              static_cast<unsigned long long>(loads[1].helped_services));
  CHECK(loads[1].helped_services > 0);
  // Whether the owner meets A on its helper is up to the scheduler: hundreds to thousands of
  // put-offs a run here, but once in a loaded sanitizer run none, so it is reported, not asserted.
  // What must hold either way is asserted above: A's frames are whole, in order and unchanged.
  if (loads[0].deferred_services == 0) WARN("the owner never found A on its helper this run");
}

TEST_CASE("work stealing: a worker with only quiet streams is woken to help a stuck peer", "[engine][stealing]") {
  // Worker 1's one stream Q never gets input, so nothing of its own wakes it. Worker 0 is held in
  // H's bursts while L (also worker 0) plays in real time: L's marks wait, and it is L's own
  // producer that rings worker 1 once they have waited past the threshold. That takes a second
  // L block within one burst (the first starts the wait): bursts of 40 s of audio hold worker 0
  // for ~40 ms in a release build, ~7 of L's 5.3 ms blocks (12 s bursts, ~12 ms, sometimes
  // fitted between two blocks and nobody was called). L's look-ahead is 40 ms, so it has frames
  // due during every burst (a stream is served when a frame is due: with the horizon's 1.02 s
  // none of L's would be until the last burst); its frames must equal an undisturbed run's.
  const Utterance u = load_utterance("human_alsa_front_left");
  RunOptions alone;
  alone.latency = 0.04;
  const std::vector<Frame> undisturbed = run_engine(u, alone).frames[0];
  for (const double steal_after : {0.0005, 0.0}) {
    INFO("steal after " << steal_after << " s");
    sinks::MemorySink sink;
    engine::Engine e(two_workers(steal_after));
    constexpr double kBurstSeconds = 40.0;
    constexpr int kBursts = 3;
    // A ring for all of them: a sanitizer build is still on one burst when the next comes.
    const auto heavy = e.add_stream(stream_on(u, 0, kBursts * kBurstSeconds + 1.0));
    const auto quiet = e.add_stream(stream_on(u, 1, 1.0));
    const auto light = e.add_stream(stream_on(u, 0, 20.0, alone.latency));
    const auto feeder = start_realtime(e, sink, {aligned_replay(e.input(light), u)});
    const double play_seconds = static_cast<double>(u.clip.samples.size()) / u.clip.sample_rate;
    std::uint64_t first = 0;
    for (int b = 0; b < kBursts; ++b) {
      std::this_thread::sleep_for(std::chrono::duration<double>(0.25 * play_seconds));
      push_tiled(e.input(heavy), u, first, static_cast<std::size_t>(kBurstSeconds * u.clip.sample_rate));
    }
    e.input(heavy).end_of_input(rt::steady_now_ns());
    feeder->join();
    e.input(quiet).end_of_input(rt::steady_now_ns());
    REQUIRE(e.wait_finished(std::chrono::seconds(120)));
    e.stop();
    check_frames(sink, e, light, undisturbed);
    CHECK(e.stats().streams[light].audio_blocks_dropped == 0);
    const auto loads = e.worker_loads();
    std::printf("quiet helper, stealing after %.1f ms: %llu services helped\n", steal_after * 1e3,
                static_cast<unsigned long long>(loads[1].helped_services));
    if (steal_after > 0.0)
      CHECK(loads[1].helped_services > 0);
    else
      CHECK(loads[1].helped_services == 0);
  }
}
