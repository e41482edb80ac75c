// The analysis kernels one at a time, each on real speech (the bench's 48 kHz recording) with
// the settings FeatureExtractor gives it at 48 kHz, so a change to one kernel is measured
// apart from the others. Run:
//   build/<dir>/tests/jali_microbench --benchmark_filter=Kernel
// Counter `calls_per_stream_second`: how often a stream calls the kernel per second of 48 kHz
// audio (100 feature frames at the 10 ms step, 750 batches of 8 pitch samples, 125 high-band
// sub-frames), so time per call x that counter is the kernel's share of a stream-second
// (BM_AnalysisFeatures48k is the sum of them plus the bookkeeping between them).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/feature_frame.h"
#include "analysis/fir_decimator.h"
#include "analysis/hf_band_energy.h"
#include "analysis/intensity_window.h"
#include "analysis/pitch_candidates.h"
#include "analysis/pitch_path.h"
#include "analysis/streaming_intensity.h"
#include "support/corpus_utterance.h"

namespace {

using namespace jali::analysis;

// The defaults FeatureExtractor runs at 48 kHz (feature_extractor.cpp derives the same values).
struct At48k {
  jali::FeatureConfig c;
  int decimation = 0;
  double pitch_rate = 0.0;
  At48k() {
    c.sample_rate = 48000;
    decimation = static_cast<int>(std::floor(c.sample_rate / c.pitch_min_rate_hz));
    pitch_rate = static_cast<double>(c.sample_rate) / decimation;
  }
  static constexpr int kHfLength = 512, kHfTaper = 128;  // the power of two >= 10 ms, a quarter of it
};

const std::vector<float>& speech() {
  static const std::vector<float> x =
      jali::test::corpus_clip("human_alsa_front_left").samples;
  return x;
}

// The recording low-passed and decimated as the pitch analysis sees it (6 kHz); samples
// before the start count as zeros, as in the extractor.
const std::vector<float>& pitch_signal() {
  static const std::vector<float> y = [] {
    const At48k s;
    const FirDecimator d(s.decimation);
    const auto& x = speech();
    std::vector<float> padded(static_cast<std::size_t>(d.taps()), 0.0f);
    padded.insert(padded.end(), x.begin(), x.end());
    std::vector<float> out;
    for (std::int64_t m = 0;; ++m) {
      const std::int64_t first = d.first_input(m) + d.taps();  // index into padded
      if (first + d.taps() > static_cast<std::int64_t>(padded.size())) break;
      out.push_back(d.apply(std::span(padded).subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(d.taps()))));
    }
    return out;
  }();
  return y;
}

PitchCandidateAnalyzer pitch_analyzer() {
  const At48k s;
  return PitchCandidateAnalyzer(s.pitch_rate, s.c.pitch_floor_hz, s.c.pitch_ceiling_hz, s.c.max_candidates,
                                s.c.voicing_threshold, s.c.octave_cost);
}

// Where each 10 ms frame's pitch window starts in pitch_signal(), for the frames inside it.
std::vector<std::size_t> pitch_windows(const PitchCandidateAnalyzer& a) {
  const auto n = static_cast<std::int64_t>(pitch_signal().size());
  std::vector<std::size_t> starts;
  for (int k = 0;; ++k) {
    const std::int64_t first = a.first_sample(k * At48k().c.step);
    if (first + a.span() > n) break;
    if (first >= 0) starts.push_back(static_cast<std::size_t>(first));
  }
  return starts;
}

void calls_per_stream_second(benchmark::State& state, double calls) {
  state.counters["calls_per_stream_second"] = calls;
}

}  // namespace

// Low-pass + decimation by 8 for the pitch signal: one batch of 8 outputs, as pump() asks.
void BM_KernelDecimator48k(benchmark::State& state) {
  const At48k s;
  const FirDecimator d(s.decimation);
  constexpr int kBatch = 8;
  const auto& x = speech();
  const std::size_t need = static_cast<std::size_t>(s.decimation * (kBatch - 1) + d.taps());
  const std::size_t stride = static_cast<std::size_t>(s.decimation * kBatch);
  float y[kBatch];
  std::size_t at = 0;
  for (auto _ : state) {
    if (at + need > x.size()) at = 0;
    d.apply(std::span(x).subspan(at, need), kBatch, y);
    benchmark::DoNotOptimize(y);
    at += stride;
  }
  calls_per_stream_second(state, s.pitch_rate / kBatch);
  state.SetLabel(std::to_string(d.taps()) + " taps, 8 outputs");
}

// Praat's intensity (64 ms Kaiser window, 100 Hz minimum pitch, 48 kHz), streamed: per
// iteration, the chunks that complete the next frame's window, added to every frame they
// belong to, and that frame's power.
void BM_KernelIntensityFrame48k(benchmark::State& state) {
  const At48k s;
  const auto& x = speech();
  const IntensityWindow window(s.c.sample_rate, s.c.intensity_min_pitch_hz);
  const auto n = static_cast<std::int64_t>(x.size());
  const auto make = [&] { return StreamingIntensity(window, s.c.sample_rate, s.c.step, 16); };
  StreamingIntensity intensity = make();
  std::int64_t k = 0;
  for (auto _ : state) {
    std::int64_t end = intensity.window_end(k, n);
    if (end >= n) {  // the recording again, from a fresh stream
      state.PauseTiming();
      intensity = make();
      k = 0;
      end = intensity.window_end(k, n);
      state.ResumeTiming();
    }
    while (intensity.added_until() + intensity.chunk() <= end)
      intensity.add_chunk(std::span(x).subspan(static_cast<std::size_t>(intensity.added_until()), static_cast<std::size_t>(intensity.chunk())),
                          k, n);
    const auto added = static_cast<std::size_t>(intensity.added_until());
    benchmark::DoNotOptimize(intensity.power(k, std::span(x).subspan(added, static_cast<std::size_t>(end) - added), n));
    ++k;
  }
  calls_per_stream_second(state, 1.0 / s.c.step);
  state.SetLabel(std::to_string(2 * window.half() + 1) + "-sample window, 10 ms step");
}

// One high-band sub-frame: taper, 512-point real FFT, the 8-20 kHz band's energy.
void BM_KernelHfSubframe48k(benchmark::State& state) {
  const At48k s;
  HfBandEnergy hf(s.c.sample_rate, At48k::kHfLength, At48k::kHfTaper, s.c.hf_low_hz,
                  std::min(s.c.hf_high_hz, 0.5 * s.c.sample_rate), s.c.hf_smoothing_hz);
  const auto& x = speech();
  std::size_t at = 0;
  for (auto _ : state) {
    if (at + At48k::kHfLength > x.size()) at = 0;
    benchmark::DoNotOptimize(hf.energy(std::span(x).subspan(at, At48k::kHfLength)));
    at += static_cast<std::size_t>(hf.hop());
  }
  calls_per_stream_second(state, static_cast<double>(s.c.sample_rate) / hf.hop());
}

// The pitch candidates of one frame (Boersma's autocorrelation, first pass), the frames of the
// recording in turn: silences, unvoiced and voiced frames in their natural mix.
void BM_KernelPitchFrame(benchmark::State& state) {
  PitchCandidateAnalyzer a = pitch_analyzer();
  const auto starts = pitch_windows(a);
  const auto& y = pitch_signal();
  PitchCandidates c;
  std::size_t k = 0;
  for (auto _ : state) {
    a.analyse(std::span(y).subspan(starts[k], static_cast<std::size_t>(a.span())), c, false);
    benchmark::DoNotOptimize(c);
    k = (k + 1) % starts.size();
  }
  calls_per_stream_second(state, 1.0 / At48k().c.step);
  state.SetLabel(std::to_string(a.span()) + " samples at 6 kHz");
}

// The second pass on the candidate the path chose (Brent maximisation of the sinc-interpolated
// autocorrelation), once per voiced frame: here on the strongest candidate of each frame that
// has one.
void BM_KernelPitchRefine(benchmark::State& state) {
  PitchCandidateAnalyzer a = pitch_analyzer();
  struct Voiced {
    PitchCandidates c;
    std::vector<double> r;
    int best = 0;
  };
  std::vector<Voiced> frames;
  const auto& y = pitch_signal();
  for (const std::size_t first : pitch_windows(a)) {
    Voiced v;
    a.analyse(std::span(y).subspan(first, static_cast<std::size_t>(a.span())), v.c, false);
    for (int i = 1; i < v.c.count; ++i)
      if (v.best == 0 || v.c.strength[static_cast<std::size_t>(i)] > v.c.strength[static_cast<std::size_t>(v.best)])
        v.best = i;
    if (v.best == 0) continue;
    const auto r = a.autocorrelation();
    v.r.assign(r.begin(), r.end());
    frames.push_back(std::move(v));
  }
  const double voiced_share = static_cast<double>(frames.size()) / static_cast<double>(pitch_windows(a).size());
  std::size_t k = 0;
  for (auto _ : state) {
    PitchCandidates c = frames[k].c;
    a.refine(frames[k].r, c, frames[k].best);
    benchmark::DoNotOptimize(c);
    k = (k + 1) % frames.size();
  }
  // Frames with a voiced candidate; the path picks one for fewer of them.
  calls_per_stream_second(state, voiced_share / At48k().c.step);
}

// The streaming Viterbi pitch path: one frame's candidates in, the frame 10 frames back decided.
void BM_KernelPitchPath(benchmark::State& state) {
  PitchCandidateAnalyzer a = pitch_analyzer();
  const auto& y = pitch_signal();
  std::vector<PitchCandidates> frames;
  std::vector<double> peaks;
  double peak = 0.0;
  for (const std::size_t first : pitch_windows(a)) {
    PitchCandidates c;
    a.analyse(std::span(y).subspan(first, static_cast<std::size_t>(a.span())), c, false);
    peak = std::max(peak, c.raw_peak);
    frames.push_back(c);
  }
  for (const PitchCandidates& c : frames) peaks.push_back(peak > 0.0 ? std::min(1.0, c.local_peak / peak) : 0.0);
  const At48k s;
  PitchPathConfig pc;
  pc.ceiling_hz = a.ceiling_hz();
  pc.silence_threshold = s.c.silence_threshold;
  pc.voicing_threshold = s.c.voicing_threshold;
  pc.octave_cost = s.c.octave_cost;
  pc.octave_jump_cost = s.c.octave_jump_cost;
  pc.voiced_unvoiced_cost = s.c.voiced_unvoiced_cost;
  pc.time_step = s.c.step;
  pc.lookahead = s.c.pitch_lookahead_frames;
  PitchPath path(pc);
  PitchDecision d;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(path.push(frames[k], peaks[k], d));
    k = (k + 1) % frames.size();
  }
  calls_per_stream_second(state, 1.0 / s.c.step);
}

BENCHMARK(BM_KernelDecimator48k);
BENCHMARK(BM_KernelIntensityFrame48k);
BENCHMARK(BM_KernelHfSubframe48k);
BENCHMARK(BM_KernelPitchFrame);
BENCHMARK(BM_KernelPitchRefine);
BENCHMARK(BM_KernelPitchPath);
