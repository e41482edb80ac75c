// Engine life cycle: configuration errors, start/stop in any order, streams that never end,
// deadline accounting.
#include <catch2/catch.hpp>
#include <thread>

#include "support/engine_test_support.h"
#include "runtime/rt/wall_clock.h"

using namespace jali;
using namespace jali::test;

TEST_CASE("engine refuses bad configuration", "[engine][lifecycle]") {
  CHECK_THROWS_AS(engine::Engine(engine::EngineConfig{0}), std::invalid_argument);
  engine::Engine e;
  engine::StreamConfig offline;
  offline.pipeline.latency = std::nullopt;
  CHECK_THROWS_AS(e.add_stream(offline), std::invalid_argument);
  engine::StreamConfig negative;
  negative.pipeline.latency = -0.01;
  CHECK_THROWS_AS(e.add_stream(negative), std::invalid_argument);
  engine::StreamConfig bad_worker;
  bad_worker.pipeline.latency = 0.0;
  bad_worker.worker = 3;
  CHECK_THROWS_AS(e.add_stream(bad_worker), std::invalid_argument);
  engine::StreamConfig ok;
  ok.pipeline.latency = 0.0;
  e.add_stream(ok);
  e.start();
  CHECK_THROWS_AS(e.add_stream(ok), std::logic_error);
  CHECK_THROWS_AS(e.start(), std::logic_error);
  CHECK_THROWS_AS(e.input(5), std::out_of_range);
  e.stop();
  e.stop();  // idempotent
}

TEST_CASE("an engine that is never started, or stopped at once, cleans up", "[engine][lifecycle]") {
  {
    engine::Engine e;
    engine::StreamConfig sc;
    sc.pipeline.latency = 0.02;
    e.add_stream(sc);
  }
  {
    // Sinks first: the engine's destructor drains into them.
    sinks::MemorySink sink;
    engine::Engine e(engine::EngineConfig{4});
    e.add_sink(sink);
    e.start();
    e.stop();
    CHECK(sink.closed());
  }
}

TEST_CASE("stop() finishes streams whose input never ended, emitting what they have", "[engine][lifecycle]") {
  const Utterance u = load_utterance("human_librivox_0880");
  // Sinks first: the engine's destructor drains into them.
  sinks::MemorySink sink;
  engine::Engine e;
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = u.clip.sample_rate;
  sc.pipeline.latency = 0.05;
  const auto id = e.add_stream(sc);
  e.add_sink(sink);
  e.start();
  auto& in = e.input(id);
  const std::size_t n = static_cast<std::size_t>(u.clip.sample_rate);  // one second
  for (const auto& p : u.speech.phonemes)
    if (p.end.seconds < 1.0) in.push_phoneme(p);
  in.push_audio(std::span<const float>(u.clip.samples).first(n), 0, rt::steady_now_ns());
  CHECK_FALSE(e.wait_finished(std::chrono::milliseconds(50)));
  e.stop();
  const auto s = e.stats().streams[0];
  CHECK(s.finished);
  CHECK(sink.closed());
  CHECK(sink.check(0).frames == 60);  // frames 0..59: t < 1 s, the audio there is
  CHECK(sink.check(0).index_breaks == 0);
  CHECK(sink.check(0).invalid_values == 0);
}

TEST_CASE("every frame carries arrival and emit times, and a tiny deadline is missed and counted",
          "[engine][deadline]") {
  const Utterance u = load_utterance("espeak_bilabial");
  RunOptions o;
  o.latency = 0.02;
  const EngineRun normal = run_engine(u, o);
  for (const Frame& f : normal.frames[0]) {
    REQUIRE(f.audio_arrival_ns > 0);
    REQUIRE(f.emit_ns >= f.audio_arrival_ns);
  }
  // D = 1 ns: every frame is late, and the counter says so.
  // Sinks first: the engine's destructor drains into them.
  sinks::MemorySink sink(false);
  engine::Engine e;
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = u.clip.sample_rate;
  sc.pipeline.latency = 0.02;
  sc.deadline_seconds = 1e-9;
  const auto id = e.add_stream(sc);
  e.add_sink(sink);
  engine::ReplayFeeder feeder({aligned_replay(e.input(id), u)}, {});
  e.start();
  feeder.start();
  feeder.join();
  REQUIRE(e.wait_finished(std::chrono::seconds(30)));
  e.stop();
  const auto s = e.stats().streams[0];
  CHECK(s.deadline_misses == s.frames);
  CHECK(s.frames == normal.frames[0].size());
  const std::string line = engine::format_stats_line(s);
  CHECK(line.find(std::to_string(s.frames) + " deadline misses") != std::string::npos);
}

TEST_CASE("the engine total is muted and finished only when every stream is", "[engine]") {
  engine::EngineStats stats;
  CHECK_FALSE(stats.total().muted);  // no streams: nothing to say
  CHECK_FALSE(stats.total().finished);
  engine::StreamStats a, b;
  a.frames = 10;
  b.frames = 30;
  a.muted = true;
  a.finished = true;
  stats.streams = {a, b};
  auto t = stats.total();
  CHECK(t.frames == 40);
  CHECK_FALSE(t.muted);
  CHECK_FALSE(t.finished);
  CHECK(engine::format_stats_line(t).find("muted") == std::string::npos);
  stats.streams[1].muted = true;
  stats.streams[1].finished = true;
  t = stats.total();
  CHECK(t.muted);
  CHECK(t.finished);
  CHECK(engine::format_stats_line(t).find("; muted") != std::string::npos);
}
