// Kernels of the co-articulation side and the whole per-frame path : solver
// step (one phoneme event in, articulations out), curve sampling (one frame from the motion
// curves), one VoicePipeline frame at 48 kHz / 60 fps, the bench's histogram record, and the
// compute probe `jali bench` reports. OSC encoding is in net_bench.cpp, analysis kernels in
// analysis_bench.cpp. Run:
//   build/<dir>/tests/jali_microbench --benchmark_filter='Solver|Sampler|Pipeline|Histogram' --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "coarticulation/articulation.h"
#include "coarticulation/frame_sampler.h"
#include "coarticulation/model_params.h"
#include "coarticulation/solver.h"
#include "coarticulation/viseme_table.h"
#include "runtime/formats/audio_file.h"
#include "tools/bench/bench_material.h"
#include "runtime/rt/latency_histogram.h"
#include "runtime/formats/phoneme_file.h"
#include "support/test_data.h"
#include "runtime/pipeline/voice_pipeline.h"

namespace {


const jali::AlignedSpeech& speech() {
  static const jali::AlignedSpeech s = jali::read_phoneme_file(jali::test::corpus("human_alsa_front_left.TextGrid"));
  return s;
}

// Solver step: each iteration pushes every phoneme of the utterance and drains after each push.
void BM_SolverStep(benchmark::State& state) {
  const auto& events = speech().phonemes;
  jali::ModelParams params;
  jali::CoarticulationSolver solver(params, jali::VisemeTable::defaults());
  std::vector<jali::Articulation> out(256);
  std::vector<jali::Constraint> cons(256);
  for (auto _ : state) {
    solver.reset();
    std::size_t n = 0;
    for (const auto& e : events) {
      solver.push(e);
      n += solver.drain(out);
      solver.drain_constraints(cons);
    }
    solver.finish();
    n += solver.drain(out);
    solver.drain_constraints(cons);
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(events.size()));
  state.SetLabel("per item = one phoneme event");
}
BENCHMARK(BM_SolverStep)->Unit(benchmark::kMicrosecond);

// Curve sampling: the utterance's articulations and constraints loaded, then one frame sampled
// at each 1/60 s; per item = one frame.
void BM_SamplerFrame(benchmark::State& state) {
  const auto& events = speech().phonemes;
  jali::ModelParams params;
  jali::CoarticulationSolver solver(params, jali::VisemeTable::defaults());
  std::vector<jali::Articulation> arts, buf(256);
  std::vector<jali::Constraint> cons, cbuf(256);
  auto take = [&] {
    arts.insert(arts.end(), buf.begin(), buf.begin() + static_cast<long>(solver.drain(buf)));
    cons.insert(cons.end(), cbuf.begin(), cbuf.begin() + static_cast<long>(solver.drain_constraints(cbuf)));
  };
  for (const auto& e : events) {
    solver.push(e);
    take();
  }
  solver.finish();
  take();
  const double duration = speech().duration.seconds;
  const auto frames = static_cast<std::int64_t>(duration * 60.0);
  jali::FrameSampler sampler(params, jali::VisemeTable::defaults());
  jali::Frame f;
  for (auto _ : state) {
    state.PauseTiming();
    sampler.reset();
    state.ResumeTiming();
    std::size_t a = 0, c = 0;
    for (std::int64_t k = 0; k < frames; ++k) {
      const double t = static_cast<double>(k) / 60.0;
      // Feed what starts before this frame plus a second ahead, as the pipeline keeps curves.
      while (a < arts.size() && arts[a].start.seconds < t + 1.0) sampler.add(arts[a++]);
      while (c < cons.size() && cons[c].start.seconds < t + 1.0) sampler.add(cons[c++]);
      sampler.sample(jali::MediaTime{t}, 0.333f, 0.5f, f);
      benchmark::DoNotOptimize(f);
    }
  }
  state.SetItemsProcessed(state.iterations() * frames);
  state.SetLabel("per item = one 60 fps frame");
}
BENCHMARK(BM_SamplerFrame)->Unit(benchmark::kMicrosecond);

// The whole per-frame path of one voice: 800 samples of 48 kHz audio (1/60 s), the phonemes
// due, the frame pulled. L = 40 ms, running statistics (what a stream runs).
void BM_PipelineFrame48k(benchmark::State& state) {
  const auto m = jali::bench::load_material(jali::test::corpus("human_alsa_front_left.wav"),
                                            jali::test::corpus("human_alsa_front_left.TextGrid"), 48000, 10.0);
  jali::PipelineConfig config;
  config.sample_rate = 48000;
  config.fps = 60.0;
  config.latency = 0.040;
  std::vector<jali::Frame> out(64);
  std::int64_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    jali::VoicePipeline p(config);
    state.ResumeTiming();
    std::size_t next = 0;
    const auto& ph = m.speech.phonemes;
    for (std::size_t i = 0; i < m.clip.samples.size(); i += 800) {
      const double t = static_cast<double>(i) / 48000.0;
      while (next < ph.size() && ph[next].end.seconds <= t) p.push_phoneme(ph[next++]);
      p.push_audio(std::span<const float>(m.clip.samples).subspan(i, std::min<std::size_t>(800, m.clip.samples.size() - i)));
      frames += static_cast<std::int64_t>(p.pull_frames(out));
    }
  }
  state.SetItemsProcessed(frames);
  state.SetLabel("per item = one frame (10 s, 48 kHz, 60 fps, L 40 ms)");
}
BENCHMARK(BM_PipelineFrame48k)->Unit(benchmark::kMillisecond);

// One voice of BM_PipelineRoundRobin48k: a pipeline and where it is in the utterance.
struct RoundRobinVoice {
  std::unique_ptr<jali::VoicePipeline> pipeline;
  std::size_t fed = 0, next = 0;
};

// Serves one voice its next 256-sample block: the phonemes due, the audio, the frames.
inline void step(RoundRobinVoice& voice, const jali::bench::BenchMaterial& m, std::vector<jali::Frame>& out) {
  constexpr std::size_t kBlock = 256;
  const auto& ph = m.speech.phonemes;
  const double t = static_cast<double>(voice.fed + kBlock) / 48000.0;
  while (voice.next < ph.size() && ph[voice.next].end.seconds <= t) voice.pipeline->push_phoneme(ph[voice.next++]);
  voice.pipeline->push_audio(std::span<const float>(m.clip.samples).subspan(voice.fed, kBlock));
  benchmark::DoNotOptimize(voice.pipeline->pull_frames(out));
  voice.fed += kBlock;
}

// step() in the timed loop, not inlined, so that a cache profiler can count the round robin
// alone: valgrind --tool=callgrind --cache-sim=yes --toggle-collect='*serve_block*' (this
// valgrind's cachegrind has no --toggle-collect).
[[gnu::noinline]] void serve_block(RoundRobinVoice& voice, const jali::bench::BenchMaterial& m,
                                   std::vector<jali::Frame>& out) {
  step(voice, m, out);
}

// Many voices on one thread, as a real-time engine worker serves them: N pipelines, one
// 256-sample block each in turn (a device period at 48 kHz), phonemes due, frames pulled. Each
// voice plays the utterance from its own offset (as the bench's phased streams). realtime_x
// against N = 1 is the price a real-time worker pays for state gone cold between two blocks of
// a stream, for the whole pipeline (BM_AnalysisRoundRobin48k: the analysis alone).
void BM_PipelineRoundRobin48k(benchmark::State& state) {
  const auto voices = static_cast<std::size_t>(state.range(0));
  const auto m = jali::bench::load_material(jali::test::corpus("human_alsa_front_left.wav"),
                                            jali::test::corpus("human_alsa_front_left.TextGrid"), 48000, 10.0);
  constexpr std::size_t kBlock = 256;
  const std::size_t usable = m.clip.samples.size() / kBlock * kBlock;
  jali::PipelineConfig config;
  config.sample_rate = 48000;
  config.fps = 60.0;
  config.latency = 0.040;
  auto restart = [&](RoundRobinVoice& voice) {
    voice.pipeline = std::make_unique<jali::VoicePipeline>(config);
    voice.fed = 0;
    voice.next = 0;
  };
  std::vector<jali::Frame> out(64);
  std::vector<RoundRobinVoice> v(voices);
  for (std::size_t i = 0; i < voices; ++i) {
    restart(v[i]);
    // Bring each voice to its own point of the speech first.
    const std::size_t offset = usable / voices * i / kBlock * kBlock;
    while (v[i].fed < offset) step(v[i], m, out);
  }
  std::int64_t blocks = 0;
  for (auto _ : state) {
    for (RoundRobinVoice& voice : v) {
      if (voice.fed + kBlock > usable) {
        state.PauseTiming();
        restart(voice);
        state.ResumeTiming();
      }
      serve_block(voice, m, out);
      ++blocks;
    }
  }
  const double stream_seconds = static_cast<double>(blocks) * kBlock / 48000.0;
  state.counters["realtime_x"] = benchmark::Counter(stream_seconds, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PipelineRoundRobin48k)->Arg(1)->Arg(16)->Arg(128)->Arg(512)->Unit(benchmark::kMicrosecond);

void BM_HistogramRecord(benchmark::State& state) {
  jali::rt::FineHistogram h;
  std::int64_t v = 12345;
  for (auto _ : state) {
    h.record(v);
    v = (v * 1103515245 + 12345) & 0xFFFFFFF;
    benchmark::DoNotOptimize(h);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_HistogramRecord);

}  // namespace
