// Speed of the streaming analysis (10 s of 48 kHz speech in <= 10 ms on one
// core, >= 1000x real time). Speech: a corpus recording looped to 10 s, fed in 10 ms
// blocks as a live stream would be. Run:
//   build/<dir>/tests/jali_microbench --benchmark_filter=Analysis
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "analysis/feature_extractor.h"
#include "analysis/jali_estimator.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "runtime/pipeline/analysis_tables.h"
#include "support/corpus_utterance.h"

namespace {

std::vector<float> speech_seconds(const std::string& id, double seconds, int* rate) {
  const jali::AudioClip clip = jali::test::corpus_clip(id);
  *rate = clip.sample_rate;
  std::vector<float> x;
  const auto n = static_cast<std::size_t>(seconds * clip.sample_rate);
  while (x.size() < n) x.insert(x.end(), clip.samples.begin(), clip.samples.end());
  x.resize(n);
  return x;
}

void analyse_stream(benchmark::State& state, const std::string& id) {
  int rate = 0;
  const auto x = speech_seconds(id, 10.0, &rate);
  const std::size_t block = static_cast<std::size_t>(rate / 100);
  jali::FeatureConfig config;
  config.sample_rate = rate;
  std::vector<jali::FeatureFrame> out(2048);
  for (auto _ : state) {
    jali::FeatureExtractor ex(config);
    std::size_t frames = 0;
    for (std::size_t i = 0; i < x.size(); i += block)
      frames += ex.process(std::span(x).subspan(i, std::min(block, x.size() - i)), out);
    frames += ex.flush(out);
    benchmark::DoNotOptimize(frames);
  }
  state.counters["realtime_x"] =
      benchmark::Counter(10.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(rate) + " Hz, 10 s, 10 ms blocks");
}

void BM_AnalysisFeatures48k(benchmark::State& s) { analyse_stream(s, "human_alsa_front_left"); }
void BM_AnalysisFeatures32k(benchmark::State& s) { analyse_stream(s, "festival_slt_question"); }
void BM_AnalysisFeatures22k(benchmark::State& s) { analyse_stream(s, "espeak_loud_emphatic"); }
void BM_AnalysisFeatures16k(benchmark::State& s) { analyse_stream(s, "human_librivox_0880"); }

// Construction alone (FFT plans, windows, rings): what a new voice costs.
void BM_AnalysisExtractorSetup48k(benchmark::State& state) {
  jali::FeatureConfig config;
  config.sample_rate = 48000;
  for (auto _ : state) {
    jali::FeatureExtractor ex(config);
    benchmark::DoNotOptimize(&ex);
  }
}

// The JA/LI estimator on 10 s of frames with one phoneme per 80 ms.
void BM_AnalysisJaliRunning(benchmark::State& state) {
  int rate = 0;
  const auto x = speech_seconds("espeak_loud_emphatic", 10.0, &rate);
  jali::FeatureConfig config;
  config.sample_rate = rate;
  jali::FeatureExtractor ex(config);
  std::vector<jali::FeatureFrame> frames(ex.max_frames(x.size()) + ex.max_flush_frames());
  std::size_t n = ex.process(x, frames);
  n += ex.flush(std::span(frames).subspan(n));
  frames.resize(n);
  std::vector<jali::PhonemeEvent> events;
  const jali::Phoneme cycle[] = {jali::Phoneme::s, jali::Phoneme::AA, jali::Phoneme::t, jali::Phoneme::m,
                                 jali::Phoneme::IY, jali::Phoneme::p};
  for (int i = 0; i < 125; ++i) {
    jali::PhonemeEvent e;
    e.phoneme = cycle[i % 6];
    e.stress = jali::is(e.phoneme, jali::kVowel) ? jali::Stress::Primary : jali::Stress::None;
    e.start = jali::MediaTime(0.08 * i);
    e.end = jali::MediaTime(0.08 * (i + 1));
    events.push_back(e);
  }
  const jali::JaliEstimatorConfig jc;
  for (auto _ : state) {
    auto keys = jali::estimate_jali_keys(events, frames, jali::StatsMode::Running, jc);
    benchmark::DoNotOptimize(keys.data());
  }
}

}  // namespace

// Many streams on one thread, as an engine worker serves them in real time: N extractors, one
// 256-sample block each in turn (a device period at 48 kHz), so each stream's state has gone
// cold by its next block. realtime_x: stream-seconds per CPU second; against N = 1 it is the
// price of the caches that a real-time worker pays and an as-fast-as-possible run does not.
void BM_AnalysisRoundRobin48k(benchmark::State& state) {
  const auto streams = static_cast<std::size_t>(state.range(0));
  int rate = 0;
  const auto x = speech_seconds("human_alsa_front_left", 2.0, &rate);
  constexpr std::size_t kBlock = 256;
  jali::FeatureConfig config;
  config.sample_rate = rate;
  config.table_interner = &jali::shared_analysis_tables();  // as every pipeline has them
  std::vector<jali::FeatureExtractor> extractors;
  extractors.reserve(streams);
  for (std::size_t i = 0; i < streams; ++i) extractors.emplace_back(config);
  std::vector<jali::FeatureFrame> out(extractors.front().max_frames(kBlock));
  std::size_t at = 0;
  for (auto _ : state) {
    // One pass: every stream gets its next block (streams read the clip from different places).
    for (std::size_t i = 0; i < streams; ++i) {
      const std::size_t from = (at + i * 4096) % (x.size() - kBlock);
      benchmark::DoNotOptimize(extractors[i].process(std::span(x).subspan(from, kBlock), out));
    }
    at += kBlock;
  }
  const double stream_seconds = static_cast<double>(state.iterations()) * static_cast<double>(streams * kBlock) / rate;
  // Stream-seconds analysed per second of CPU: the real-time factor of one core.
  state.counters["realtime_x"] = benchmark::Counter(stream_seconds, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_AnalysisFeatures48k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalysisFeatures32k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalysisFeatures22k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalysisFeatures16k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalysisRoundRobin48k)->Arg(1)->Arg(16)->Arg(128)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnalysisExtractorSetup48k)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnalysisJaliRunning)->Unit(benchmark::kMicrosecond);
