#pragma once
// Shared by the engine tests: the dev corpus (support/corpus_utterance.h), the offline reference
// (render_aligned_speech with running statistics: what `jali render --stats running` computes),
// an engine run over file replay, audio handed over in bursts, and frame comparisons.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "runtime/engine/engine.h"
#include "runtime/engine/replay_feeder.h"
#include "runtime/pipeline/offline_render.h"
#include "runtime/rt/wall_clock.h"
#include "runtime/sinks/memory_sink.h"
#include "support/corpus_utterance.h"
#include "support/test_data.h"

namespace jali::test {

// The offline reference frames (running statistics, as a stream computes them): what
// `jali render --stats running` writes.
inline std::vector<Frame> offline_frames(const Utterance& u, double fps = 60.0) {
  RenderOptions o;
  o.fps = fps;
  o.stats = StatsMode::Running;
  return render_aligned_speech(u.clip, u.speech, o).frames;
}

// A replay stream of `u` whose phonemes the simulated aligner releases at end + aligner_lag
// (no release_samples). Fields set by name, so a field added to ReplayStream needs no edit in
// the tests. `u` must outlive the feeder (the stream holds spans of it).
inline engine::ReplayStream aligned_replay(engine::StreamInput& input, const Utterance& u, double aligner_lag = 0.0) {
  engine::ReplayStream r;
  r.input = &input;
  r.samples = u.clip.samples;
  r.phonemes = u.speech.phonemes;
  r.aligner_lag_seconds = aligner_lag;
  return r;
}

// `n` samples of `u`, tiled, from stream sample `at` on.
inline std::vector<float> tiled(const Utterance& u, std::uint64_t at, std::size_t n) {
  std::vector<float> block(n);
  for (std::size_t i = 0; i < n; ++i) block[i] = u.clip.samples[(at + i) % u.clip.samples.size()];
  return block;
}

// Hands `block` to `in` from stream sample `at` on, at once (4096 a block, all stamped now:
// seconds of audio in flight together); advances `at` past it.
inline void push_block(engine::StreamInput& in, std::span<const float> block, std::uint64_t& at) {
  for (std::size_t off = 0; off < block.size(); off += 4096) {
    const std::size_t k = std::min<std::size_t>(4096, block.size() - off);
    REQUIRE(in.push_audio(block.subspan(off, k), at + off, rt::steady_now_ns()));
  }
  at += block.size();
}

// push_block of `n` samples of `u`, tiled from `at` on; appends them to `keep` if given.
inline void push_tiled(engine::StreamInput& in, const Utterance& u, std::uint64_t& at, std::size_t n,
                       std::vector<float>* keep = nullptr) {
  const std::vector<float> block = tiled(u, at, n);
  push_block(in, block, at);
  if (keep != nullptr) keep->insert(keep->end(), block.begin(), block.end());
}

struct EngineRun {
  std::vector<std::vector<Frame>> frames;  // per stream
  engine::EngineStats stats;
  std::vector<sinks::StreamCheck> checks;
  std::string scheduling;  // the engine's and the feeder's
  std::vector<engine::WorkerLoad> loads;
};

struct RunOptions {
  double latency = 0.3;      // seconds; < 0: the stream's horizon
  double aligner_lag = 0.0;  // seconds
  bool realtime = false;
  std::size_t block = 256;
  int workers = 1;
  int streams = 1;
  double fps = 60.0;
  double feeder_tick = 0.0;  // seconds (ReplayConfig::tick_seconds)
  int priority = 0;          // SCHED_FIFO: workers at this, feeder one above (0: normal)
  double stagger = -1.0;     // seconds (ReplayConfig::stagger_seconds; < 0: one block period)
};

// Replays `u` into `options.streams` identical streams and collects their frames.
inline EngineRun run_engine(const Utterance& u, const RunOptions& options) {
  engine::EngineConfig ec;
  ec.workers = options.workers;
  ec.realtime_priority = options.priority;
  // Declared before the engine: if anything below throws, the engine's destructor still
  // drains into a sink that exists.
  sinks::MemorySink sink;
  engine::Engine e(ec);
  std::vector<engine::ReplayStream> replay;
  for (int i = 0; i < options.streams; ++i) {
    engine::StreamConfig sc;
    sc.pipeline.sample_rate = u.clip.sample_rate;
    sc.pipeline.fps = options.fps;
    sc.pipeline.stats = StatsMode::Running;
    sc.pipeline.latency = options.latency < 0.0 ? 10.0 : options.latency;  // replaced below
    if (options.latency < 0.0) {
      // The horizon is known once a pipeline exists; a probe pipeline asks it.
      VoicePipeline probe(sc.pipeline);
      sc.pipeline.latency = probe.horizon();
    }
    const auto id = e.add_stream(sc);
    replay.push_back(aligned_replay(e.input(id), u, options.aligner_lag));
  }
  e.add_sink(sink);
  engine::ReplayConfig rc;
  rc.realtime = options.realtime;
  rc.block_frames = options.block;
  rc.tick_seconds = options.feeder_tick;
  rc.stagger_seconds = options.stagger;
  rc.realtime_priority = options.priority > 0 ? options.priority + 1 : 0;
  engine::ReplayFeeder feeder(std::move(replay), rc);
  e.start();
  feeder.start();
  feeder.join();
  e.wait_finished(std::chrono::seconds(120));
  e.stop();
  EngineRun run;
  run.scheduling = e.scheduling() + "; feeder " + feeder.scheduling();
  run.stats = e.stats();
  run.loads = e.worker_loads();
  for (int i = 0; i < options.streams; ++i) {
    run.frames.push_back(sink.frames(static_cast<std::uint32_t>(i)));
    run.checks.push_back(sink.check(static_cast<std::uint32_t>(i)));
  }
  return run;
}

// Largest |a - b| over every channel (ja, li, jaw, visemes) of every frame; frames compared by
// index, missing frames count as a difference of 1.
inline double max_abs_diff(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  double m = a.size() == b.size() ? 0.0 : 1.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    m = std::max({m, std::fabs(double(a[i].ja) - b[i].ja), std::fabs(double(a[i].li) - b[i].li),
                  std::fabs(double(a[i].jaw) - b[i].jaw), std::fabs(a[i].t.seconds - b[i].t.seconds)});
    for (std::size_t v = 0; v < a[i].visemes.size(); ++v)
      m = std::max(m, std::fabs(double(a[i].visemes[v]) - b[i].visemes[v]));
  }
  return m;
}

// Mean |a - b| over every channel value of the common frames.
inline double mean_abs_diff(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    sum += std::fabs(double(a[i].ja) - b[i].ja) + std::fabs(double(a[i].li) - b[i].li) +
           std::fabs(double(a[i].jaw) - b[i].jaw);
    n += 3;
    for (std::size_t v = 0; v < a[i].visemes.size(); ++v) {
      sum += std::fabs(double(a[i].visemes[v]) - b[i].visemes[v]);
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

// Largest frame-to-frame change of any channel.
inline double max_step(const std::vector<Frame>& f) {
  double m = 0.0;
  for (std::size_t i = 1; i < f.size(); ++i) {
    m = std::max({m, std::fabs(double(f[i].ja) - f[i - 1].ja), std::fabs(double(f[i].li) - f[i - 1].li),
                  std::fabs(double(f[i].jaw) - f[i - 1].jaw)});
    for (std::size_t v = 0; v < f[i].visemes.size(); ++v)
      m = std::max(m, std::fabs(double(f[i].visemes[v]) - f[i - 1].visemes[v]));
  }
  return m;
}

// `copies` back-to-back repetitions of an utterance (audio and phonemes shifted), for long runs.
inline Utterance repeat_utterance(const Utterance& u, int copies) {
  Utterance r{u.name + " x" + std::to_string(copies), u.clip, {}};
  r.clip.samples.clear();
  const double period = static_cast<double>(u.clip.samples.size()) / u.clip.sample_rate;
  std::uint32_t words = 0;
  for (const auto& p : u.speech.phonemes)
    if (p.word != PhonemeEvent::kNoWord) words = std::max(words, p.word + 1);
  for (int k = 0; k < copies; ++k) {
    r.clip.samples.insert(r.clip.samples.end(), u.clip.samples.begin(), u.clip.samples.end());
    const double shift = k * period;
    for (PhonemeEvent p : u.speech.phonemes) {
      if (p.end.seconds > period) p.end = MediaTime(period);
      if (p.start.seconds >= p.end.seconds) continue;
      p.start = p.start + shift;
      p.end = p.end + shift;
      if (p.word != PhonemeEvent::kNoWord) p.word += static_cast<std::uint32_t>(k) * words;
      r.speech.phonemes.push_back(p);
    }
  }
  r.speech.duration = MediaTime(period * copies);
  r.speech.notation = u.speech.notation;
  return r;
}

}  // namespace jali::test
