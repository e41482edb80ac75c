// Real-time safety, proven with rt's counting harness (realtime_interposer.cpp in this binary):
// after warm-up, the audio thread and the engine worker make zero allocations, frees and lock
// acquisitions over a whole utterance - also while live controls (JA/LI overrides and releases,
// latency changes, mute) arrive from another thread and the worker applies them, and while it
// records its passes for a trace (`jali bench --trace`), past its log's capacity too.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <thread>

#include "support/engine_test_support.h"
#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/wall_clock.h"

using namespace jali;
using namespace jali::test;

TEST_CASE("audio thread and engine worker neither allocate, free nor lock after warm-up",
          "[engine][realtime]") {
  REQUIRE((rt::installed_probes() & rt::kAllocationProbe) != 0);
  REQUIRE((rt::installed_probes() & rt::kLockProbe) != 0);
  // 0: no pass trace; 64: a trace that fills during the run (an utterance takes ~100 passes or
  // more), so passes past its capacity are counted; 1 << 16: one that keeps every pass.
  const std::size_t trace_capacity = GENERATE(std::size_t{0}, std::size_t{64}, std::size_t{1} << 16);
  for (const std::string& name : {std::string("festival_slt_question"), std::string("human_alsa_front_left")}) {
    INFO(name << ", pass trace capacity " << trace_capacity);
    const Utterance u = load_utterance(name);
    engine::EngineConfig ec;
    ec.pass_trace_capacity = trace_capacity;
    engine::Engine e(ec);
    engine::StreamConfig sc;
    sc.pipeline.sample_rate = u.clip.sample_rate;
    sc.pipeline.latency = 0.04;
    const auto id = e.add_stream(sc);
    sinks::MemorySink sink(false);
    e.add_sink(sink);
    e.start();
    engine::StreamInput& in = e.input(id);

    // This thread plays the audio thread: each block pushed inside a RealtimeScope. Phonemes go
    // in (from "ingest", outside any scope) when the simulated aligner has them.
    const std::size_t block = 256;
    const auto& samples = u.clip.samples;
    std::size_t next_phoneme = 0;
    std::size_t pos = 0;
    // Live controls, sent by "ingest" (outside any scope) spread over the measured part; the
    // worker applies them inside its scope.
    const std::array<engine::StreamControl, 8> controls = {
        engine::StreamControl::jaw(0.8f),          engine::StreamControl::lip(0.2f),
        engine::StreamControl::latency(0.08),      engine::StreamControl::mute(true),
        engine::StreamControl::jaw_release(),      engine::StreamControl::mute(false),
        engine::StreamControl::latency(0.02),      engine::StreamControl::lip_release()};
    std::size_t next_control = 0, blocks = 0;
    const std::size_t warmup = static_cast<std::size_t>(0.3 * u.clip.sample_rate);
    const std::size_t control_every = std::max<std::size_t>(1, (samples.size() - warmup) / block / (controls.size() + 2));
    bool send_controls = false;
    auto feed = [&](std::size_t until) {
      while (pos < until) {
        const std::size_t n = std::min(block, until - pos);
        if (send_controls && ++blocks % control_every == 0 && next_control < controls.size())
          REQUIRE(in.push_control(controls[next_control++]));
        while (next_phoneme < u.speech.phonemes.size() &&
               u.speech.phonemes[next_phoneme].end.seconds * u.clip.sample_rate < double(pos + n)) {
          in.push_phoneme(u.speech.phonemes[next_phoneme], 0);
          ++next_phoneme;
        }
        {
          rt::RealtimeScope scope;
          in.push_audio(std::span<const float>(samples).subspan(pos, n), pos, rt::steady_now_ns());
        }
        pos += n;
        // Keep at most a few blocks in flight, as a device would.
        while (in.in_flight_frames() > 4 * block) std::this_thread::yield();
      }
      while (in.in_flight_frames() > 0) std::this_thread::yield();
    };
    // Warm-up: the first 0.3 s (first frames out, every code path touched once).
    feed(static_cast<std::size_t>(0.3 * u.clip.sample_rate));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the worker is idle again
    rt::reset_realtime_counters();
    send_controls = true;
    feed(samples.size());
    while (next_phoneme < u.speech.phonemes.size()) in.push_phoneme(u.speech.phonemes[next_phoneme++], 0);
    in.end_of_input(rt::steady_now_ns());
    REQUIRE(e.wait_finished(std::chrono::seconds(30)));
    const rt::RealtimeCounters c = rt::realtime_counters();
    e.stop();
    CHECK(c.allocations == 0);
    CHECK(c.frees == 0);
    CHECK(c.locks == 0);
    // Coverage: every pushed block and every worker wake entered a scope.
    const auto blocks_after_warmup = (samples.size() - static_cast<std::size_t>(0.3 * u.clip.sample_rate)) / block;
    CHECK(c.scopes > blocks_after_warmup);
    const auto s = e.stats().streams[0];
    CHECK(s.finished);
    CHECK(s.frames == sink.check(0).frames);
    CHECK(sink.check(0).index_breaks == 0);
    CHECK(s.audio_blocks_dropped == 0);
    CHECK(s.controls_applied == next_control);
    CHECK(next_control == controls.size());
    CHECK(s.controls_rejected == 0);
    const engine::WorkerTrace trace = e.worker_traces().at(0);
    const std::uint64_t passes = e.worker_loads().at(0).passes;
    CHECK(trace.passes.size() == std::min<std::uint64_t>(trace_capacity, passes));
    CHECK(trace.passes.size() + trace.passes_over == (trace_capacity > 0 ? passes : 0));
    std::uint64_t services = 0;
    for (std::size_t i = 0; i < trace.passes.size(); ++i) {
      const engine::PassRecord& p = trace.passes[i];
      CHECK(p.begin_ns <= p.end_ns);
      CHECK(p.cpu_ns >= 0);
      if (i > 0) CHECK(trace.passes[i - 1].end_ns <= p.begin_ns);
      services += p.services;
    }
    // Every service but those of the stop itself (Worker::finish_at_stop) is inside some pass.
    CHECK(services <= e.worker_loads().at(0).services);
    if (trace_capacity == (std::size_t{1} << 16)) CHECK(services + 1 >= e.worker_loads().at(0).services);
    std::printf("\nrealtime %s: %llu scopes after warm-up, %zu live controls, %llu allocations, %llu frees, %llu locks\n",
                name.c_str(),
                static_cast<unsigned long long>(c.scopes), next_control, static_cast<unsigned long long>(c.allocations),
                static_cast<unsigned long long>(c.frees), static_cast<unsigned long long>(c.locks));
  }
}
