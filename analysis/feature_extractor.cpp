#include "feature_extractor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lanes.h"

namespace jali {

namespace {

int pitch_decimation(const FeatureConfig& c) {
  return std::max(1, static_cast<int>(std::floor(c.sample_rate / c.pitch_min_rate_hz)));
}

analysis::PitchPathConfig path_config(const FeatureConfig& c, double ceiling) {
  analysis::PitchPathConfig p;
  p.ceiling_hz = ceiling;
  p.silence_threshold = c.silence_threshold;
  p.voicing_threshold = c.voicing_threshold;
  p.octave_cost = c.octave_cost;
  p.octave_jump_cost = c.octave_jump_cost;
  p.voiced_unvoiced_cost = c.voiced_unvoiced_cost;
  p.time_step = c.step;
  p.lookahead = c.pitch_lookahead_frames;
  return p;
}

// High-band sub-frames: the power of two >= 10 ms (512 at 32-48 kHz, 10.7 ms at 48 kHz),
// tapers of a quarter of it, so a hop of 3/4 (8 ms at 48 kHz).
int hf_length(int sample_rate) {
  int n = 8;
  while (n < 0.01 * sample_rate) n *= 2;
  return n;
}

}  // namespace

FeatureExtractor::FeatureExtractor(const FeatureConfig& config) : config_(config) {
  config_.validate();
  fs_ = config_.sample_rate;
  const double nyquist = 0.5 * fs_;
  summary_.hf_low_hz = std::min(config_.hf_low_hz, 0.5 * nyquist);
  summary_.hf_high_hz = std::min(config_.hf_high_hz, nyquist);
  const int D = pitch_decimation(config_);
  summary_.pitch_decimation = D;
  summary_.pitch_rate_hz = fs_ / D;

  analysis::IntensityWindow intensity_window(fs_, config_.intensity_min_pitch_hz);
  decimator_ = analysis::FirDecimator(D);
  pitch_ = analysis::PitchCandidateAnalyzer(summary_.pitch_rate_hz, config_.pitch_floor_hz,
                                            config_.pitch_ceiling_hz, config_.max_candidates,
                                            config_.voicing_threshold, config_.octave_cost);
  path_ = analysis::PitchPath(path_config(config_, pitch_.ceiling_hz()));
  const int N = hf_length(config_.sample_rate);
  hf_ = analysis::HfBandEnergy(fs_, N, N / 4, summary_.hf_low_hz, summary_.hf_high_hz, config_.hf_smoothing_hz);
  const int H = hf_.hop();

  const double step_samples = config_.step * fs_;
  const std::size_t chunk = 64;
  const std::size_t in_need = static_cast<std::size_t>(2 * intensity_window.half() + 1 + decimator_.taps() +
                                                       2 * N + step_samples) + chunk;
  // Frames between their intensity window's first chunk and their computation: those whose
  // windows overlap the last in_need samples and the chunk being added, and a few to spare.
  constexpr int kMaxIntensityChunk = 256;
  const int open_frames =
      static_cast<int>(std::ceil(static_cast<double>(in_need + kMaxIntensityChunk) / step_samples)) + 4;
  intensity_ = analysis::StreamingIntensity(std::move(intensity_window), fs_, config_.step, open_frames);
  if (config_.table_interner != nullptr) {
    analysis::TableInterner& tables = *config_.table_interner;
    intensity_.share_tables(tables);
    decimator_.share_tables(tables);
    pitch_.share_tables(tables);
    hf_.share_tables(tables);
  }
  // Every view of the input (a window, a sub-frame, the decimator's taps) is at most in_need long.
  input_ = analysis::SampleRing<float>(2 * in_need + 1024, in_need);
  pitch_signal_ = analysis::SampleRing<float>(
      2 * (static_cast<std::size_t>(pitch_.span()) + in_need / static_cast<std::size_t>(D)) + 256);
  hf_energy_ = analysis::SampleRing<double>(2 * (in_need / static_cast<std::size_t>(H) + 4) + 16);
  pending_.resize(static_cast<std::size_t>(config_.pitch_lookahead_frames) + 2);
  for (Pending& p : pending_) p.autocorrelation.assign(pitch_.autocorrelation_size(), 0.0);

  const double intensity_need = (intensity_.window().half() + 1) / fs_;
  const double pitch_need = (pitch_.span() / 2 + 1) / summary_.pitch_rate_hz +
                            (decimator_.taps() / 2 + D) / fs_;
  const double hf_need = intensity_.window().half_seconds() + 2.0 * N / fs_;
  summary_.latency_seconds = std::max({intensity_need, pitch_need, hf_need}) +
                             config_.pitch_lookahead_frames * config_.step;
}

std::size_t FeatureExtractor::max_frames(std::size_t block_samples) const noexcept {
  // Frames become ready as the input passes their thresholds, but the high band moves in
  // sub-frame hops and the pitch signal in decimated samples: one sample can complete a hop
  // that frees several frames when the step is shorter than a hop.
  const double granularity = hf_.hop() + decimator_.factor();
  return static_cast<std::size_t>(std::ceil((static_cast<double>(block_samples) + granularity) / (config_.step * fs_))) + 2;
}

std::size_t FeatureExtractor::max_flush_frames() const noexcept {
  return static_cast<std::size_t>(std::ceil(summary_.latency_seconds / config_.step)) +
         static_cast<std::size_t>(config_.pitch_lookahead_frames) + 4;
}

MediaTime FeatureExtractor::analysed_until() const noexcept {
  return MediaTime(static_cast<double>(emitted_) * config_.step);
}

std::int64_t FeatureExtractor::intensity_centre(std::int64_t k) const noexcept { return intensity_.centre(k); }

double FeatureExtractor::hf_subframe_centre(std::int64_t j) const noexcept {
  return static_cast<double>(j) * hf_.hop() + 0.5 * (hf_.hop() - hf_.taper());
}

std::int64_t FeatureExtractor::last_hf_subframe(std::int64_t k) const noexcept {
  // The last sub-frame whose centre is inside frame k's Kaiser window.
  const double limit = (frame_time(k) + intensity_.window().half_seconds()) * fs_ - 0.5 * (hf_.hop() - hf_.taper());
  return static_cast<std::int64_t>(std::floor(limit / hf_.hop()));
}

void FeatureExtractor::ingest(std::span<const float> samples) noexcept {
  // Sanitised in a small local buffer (NaN/Inf become 0 and are counted, near-full-scale
  // samples are counted), then appended to the ring in one copy instead of sample by sample.
  constexpr std::size_t kChunk = 64;
  float clean[kChunk];
  for (std::size_t done = 0; done < samples.size(); done += kChunk) {
    const std::size_t n = std::min(kChunk, samples.size() - done);
    // Common case first: every sample finite and below the clipping level (NaN and Inf
    // fail the comparison), checked without branches, then copied as it is.
    bool ordinary = n == kChunk;
    if (ordinary) {
      analysis::LaneMask all = {-1, -1, -1, -1};
      for (std::size_t i = 0; i < kChunk; i += analysis::kLanes) {
        const analysis::Lanes v = analysis::load_lanes(samples.data() + done + i);
        all &= (v < 0.999f) & (v > -0.999f);
      }
      for (int j = 0; j < analysis::kLanes; ++j) ordinary = ordinary && all[j] != 0;
    }
    if (ordinary) {
      input_.push(samples.subspan(done, n));
      continue;
    }
    std::int64_t nonfinite = 0, clipped = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float x = samples[done + i];
      const bool finite = std::isfinite(x);
      nonfinite += finite ? 0 : 1;
      clipped += finite && std::fabs(x) >= 0.999f ? 1 : 0;
      clean[i] = finite ? x : 0.0f;
    }
    summary_.nonfinite_samples += nonfinite;
    summary_.clipped_samples += clipped;
    input_.push(std::span<const float>(clean, n));
  }
}

bool FeatureExtractor::frame_ready(std::int64_t k, bool at_end) const noexcept {
  if (at_end) {
    if (k > last_frame_) return false;
  } else if (input_.end() < intensity_centre(k) + intensity_.window().half() + 1) {
    return false;
  }
  const std::int64_t first = pitch_.first_sample(frame_time(k));
  if (pitch_signal_.end() < first + pitch_.span()) return false;
  return hf_energy_.end() > last_hf_subframe(k);
}

void FeatureExtractor::pump(bool at_end) noexcept {
  // Decimated pitch signal: one FIR output per D input samples.
  // Up to 8 outputs per call (the decimator overlaps the work of consecutive outputs).
  const int D = decimator_.factor(), taps = decimator_.taps();
  for (;;) {
    const std::int64_t m = pitch_signal_.end();
    const std::int64_t first = decimator_.first_input(m);
    const std::int64_t spare = input_.end() - (first + taps);
    if (spare < 0) break;
    constexpr int kBatch = 8;
    const int count = static_cast<int>(std::min<std::int64_t>(kBatch, spare / D + 1));
    float y[kBatch];
    decimator_.apply(input_.view(first, static_cast<std::size_t>(D * (count - 1) + taps)), count, y);
    pitch_signal_.push(std::span<const float>(y, static_cast<std::size_t>(count)));
  }
  // Intensity: each whole chunk adds its share to the frames it belongs to while it is in
  // the cache (the samples after the end of the stream, zeros for the other analyses, are
  // left out).
  const std::int64_t limit = flushed_ ? end_sample_ : std::numeric_limits<std::int64_t>::max();
  const int chunk = intensity_.chunk();
  while (input_.end() >= intensity_.added_until() + chunk)
    intensity_.add_chunk(input_.view(intensity_.added_until(), static_cast<std::size_t>(chunk)), next_frame_, limit);
  // High-band sub-frames: sub-frame j covers samples [j H - T, (j + 1) H).
  const int H = hf_.hop();
  for (;;) {
    const std::int64_t j = hf_energy_.end();
    if (input_.end() < (j + 1) * H) break;
    hf_energy_.push(hf_.energy(input_.view(j * H - hf_.taper(), static_cast<std::size_t>(hf_.length()))));
  }
  while (frame_ready(next_frame_, at_end)) compute_frame(next_frame_++, at_end);
}

void FeatureExtractor::compute_frame(std::int64_t k, bool at_end) noexcept {
  const double t = frame_time(k);
  // Intensity: the window is clipped to the samples that exist (Praat); all but its last
  // few samples were added as they arrived (pump()).
  const int half = intensity_.window().half();
  const std::int64_t limit = at_end ? end_sample_ : std::numeric_limits<std::int64_t>::max();
  const std::int64_t added = intensity_.added_until();
  const std::int64_t tail = std::max<std::int64_t>(0, intensity_.window_end(k, limit) - added);
  Pending& p = pending_[static_cast<std::size_t>(k) % pending_.size()];
  p.intensity_power = intensity_.power(k, input_.view(added, static_cast<std::size_t>(tail)), limit);

  // High band: Kaiser-weighted mean of the sub-frame energies around t.
  const int H = hf_.hop();
  const std::int64_t j1 = last_hf_subframe(k);
  const std::int64_t j0 = std::max<std::int64_t>(0, j1 - (2 * half) / H - 2);
  double num = 0.0, den = 0.0;
  for (std::int64_t j = j0; j <= j1; ++j) {
    const double w = intensity_.window().weight_at_sample(std::llround(hf_subframe_centre(j)) - intensity_centre(k));
    num += w * hf_energy_.view(j, 1)[0];
    den += w;
  }
  p.hf_power = den > 0.0 ? num / (H * den) : 0.0;

  // Pitch candidates, then the path.
  const std::int64_t first = pitch_.first_sample(t);
  analysis::PitchCandidates& c = p.candidates;
  // The autocorrelation goes straight to the frame's slot, kept for refining the candidate
  // the path picks (when it picks one of several).
  pitch_.analyse(pitch_signal_.view(first, static_cast<std::size_t>(pitch_.span())), c,
                 config_.refine_all_pitch_candidates, p.autocorrelation);
  running_peak_ = std::max(running_peak_, c.raw_peak);
  const double peak = config_.pitch_global_peak > 0.0 ? config_.pitch_global_peak : running_peak_;
  summary_.pitch_peak = peak;
  const double ratio = peak > 0.0 ? std::min(1.0, c.local_peak / peak) : 0.0;
  analysis::PitchDecision d;
  if (path_.push(c, ratio, d)) emit(d);
}

void FeatureExtractor::emit(const analysis::PitchDecision& decision) noexcept {
  Pending& p = pending_[static_cast<std::size_t>(decision.frame) % pending_.size()];
  analysis::PitchDecision d = decision;
  if (d.voiced && !p.candidates.refined) {
    pitch_.refine(p.autocorrelation, p.candidates, d.candidate);
    d.f0_hz = p.candidates.frequency[static_cast<std::size_t>(d.candidate)];
    d.voiced = d.f0_hz > 0.0 && d.f0_hz < pitch_.ceiling_hz();
    if (!d.voiced) d.f0_hz = 0.0;
  }
  ++emitted_;
  if (out_count_ >= out_.size()) {
    ++summary_.dropped_frames;
    return;
  }
  FeatureFrame& f = out_[out_count_++];
  f.t = MediaTime(frame_time(d.frame));
  f.f0_hz = static_cast<float>(d.f0_hz);
  f.voiced = d.voiced;
  f.intensity_db = analysis::power_to_db(p.intensity_power);
  f.hf_intensity_db = analysis::power_to_db(p.hf_power);
  ++summary_.frames;
}

std::size_t FeatureExtractor::process(std::span<const float> block, std::span<FeatureFrame> out) noexcept {
  out_ = out;
  out_count_ = 0;
  if (flushed_) return 0;
  // Pump whenever the input reaches a multiple of 64 samples (and at the end of the block):
  // the work per pump stays small and the schedule does not depend on the block size.
  std::size_t done = 0;
  while (done < block.size()) {
    const std::size_t to_boundary = 64 - static_cast<std::size_t>(input_.end() & 63);
    const std::size_t n = std::min(to_boundary, block.size() - done);
    ingest(block.subspan(done, n));
    done += n;
    if ((input_.end() & 63) == 0) pump(false);
  }
  pump(false);
  summary_.samples += static_cast<std::int64_t>(block.size());
  out_ = {};
  return out_count_;
}

std::size_t FeatureExtractor::flush(std::span<FeatureFrame> out) noexcept {
  out_ = out;
  out_count_ = 0;
  if (!flushed_) {
    flushed_ = true;
    end_sample_ = input_.end();
    last_frame_ = end_sample_ > 0
                      ? static_cast<std::int64_t>(std::floor(end_sample_ / fs_ / config_.step + 1e-9))
                      : -1;
    // Absent samples after the end read as zeros for the pitch and high-band analyses.
    while (next_frame_ <= last_frame_) {
      pump(true);
      if (next_frame_ <= last_frame_) input_.push(0.0f);
    }
    analysis::PitchDecision d;
    while (path_.flush(d)) emit(d);
  }
  out_ = {};
  return out_count_;
}

}  // namespace jali
