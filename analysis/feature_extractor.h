#pragma once
// Streaming frame features (F0 + voicing, intensity, high-frequency intensity) from audio
// arriving in blocks of any size. One instance per stream, used by one thread at a time.
//
// Determinism: every frame is a function of the samples alone (samples before the start
// and after flush() count as absent, as in Praat), never of how they were split into
// blocks: feeding 1-sample blocks or the whole file gives bit-identical frames.
//
// Latency: frame k (t_k = k * step) is emitted once audio up to t_k + latency_seconds()
// has been processed (the analysis windows' half lengths plus the pitch path's fixed lag).
//
// Real-time contract: the constructor validates the configuration (throws
// std::invalid_argument) and allocates everything; process() and flush() are noexcept,
// never allocate, lock or block.
#include <cstdint>
#include <span>
#include <vector>

#include "feature_frame.h"
#include "fir_decimator.h"
#include "hf_band_energy.h"
#include "intensity_window.h"
#include "streaming_intensity.h"
#include "pitch_candidates.h"
#include "pitch_path.h"
#include "sample_ring.h"

namespace jali {

class FeatureExtractor {
 public:
  explicit FeatureExtractor(const FeatureConfig& config);

  // Consumes all of `block` (mono samples, nominally [-1, 1]; NaN/Inf are counted and
  // analysed as 0) and writes the frames that became final into `out`, in time order.
  // Returns the number written. If `out` is shorter than max_frames(block.size()),
  // the frames that do not fit are dropped and counted (summary().dropped_frames).
  std::size_t process(std::span<const float> block, std::span<FeatureFrame> out) noexcept;

  // End of stream: analyses the remaining frames (windows clipped at the last sample, as
  // Praat clips them at the end of a sound), up to the frame at or before the last sample.
  // `out` needs max_flush_frames(). After flush() the extractor accepts no more audio.
  std::size_t flush(std::span<FeatureFrame> out) noexcept;

  // Upper bounds for the output spans.
  std::size_t max_frames(std::size_t block_samples) const noexcept;
  std::size_t max_flush_frames() const noexcept;

  // Every frame with t < analysed_until() has been emitted.
  MediaTime analysed_until() const noexcept;
  double latency_seconds() const noexcept { return summary_.latency_seconds; }
  const AnalysisSummary& summary() const noexcept { return summary_; }
  const FeatureConfig& config() const noexcept { return config_; }

 private:
  struct Pending {
    double intensity_power = 0.0;
    double hf_power = 0.0;
    analysis::PitchCandidates candidates;
    std::vector<double> autocorrelation;  // for the second pass on the chosen candidate
  };

  void ingest(std::span<const float> samples) noexcept;
  void pump(bool at_end) noexcept;
  bool frame_ready(std::int64_t k, bool at_end) const noexcept;
  void compute_frame(std::int64_t k, bool at_end) noexcept;
  void emit(const analysis::PitchDecision& decision) noexcept;
  double frame_time(std::int64_t k) const noexcept { return static_cast<double>(k) * config_.step; }
  std::int64_t intensity_centre(std::int64_t k) const noexcept;
  std::int64_t last_hf_subframe(std::int64_t k) const noexcept;
  double hf_subframe_centre(std::int64_t j) const noexcept;  // in samples

  FeatureConfig config_;
  AnalysisSummary summary_;
  double fs_ = 0.0;
  analysis::StreamingIntensity intensity_;
  analysis::FirDecimator decimator_;
  analysis::PitchCandidateAnalyzer pitch_;
  analysis::PitchPath path_;
  analysis::HfBandEnergy hf_;

  analysis::SampleRing<float> input_;
  analysis::SampleRing<float> pitch_signal_;
  analysis::SampleRing<double> hf_energy_;  // one value per sub-frame j
  std::vector<Pending> pending_;             // frames waiting for their pitch decision

  std::int64_t end_sample_ = -1;      // samples in the stream, known at flush()
  std::int64_t last_frame_ = -1;      // last frame index, known at flush()
  std::int64_t next_frame_ = 0;       // next frame to analyse
  std::int64_t emitted_ = 0;          // frames decided (emitted or dropped)
  double running_peak_ = 0.0;
  bool flushed_ = false;

  std::span<FeatureFrame> out_;       // the caller's span during process()/flush()
  std::size_t out_count_ = 0;
};

}  // namespace jali
