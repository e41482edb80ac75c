#pragma once
// The audio-driven JA/LI field (paper §4.3, Tables 1-3).
//
// Candidates: lexically stressed vowels; fricatives (s z f v S Z D T) and plosives
// (p b d t g k) immediately before or after a lexically stressed vowel in the phoneme
// sequence. Each candidate is measured over its interval (PhonemeMeasurer) and compared
// with the other candidates of its class: vowels by intensity and F0, fricatives and
// plosives by high-frequency intensity, each class with its own statistics.
//   JA  of a vowel    = map(z of its mean intensity)                          (Table 1)
//   LI  of a vowel    = map(mean of the z of its intensity and of its F0)     (Table 2)
//   LI  of a fric/plo = map(z of its mean high-frequency intensity)           (Table 3)
// with map = jali_value_from_z (jali_map.h). Keys sit at the candidate's start; between
// keys the values hold (a consonant key repeats the held JA). Animator overrides win.
//
// Statistics: Global = over all candidates of the clip (the paper; offline only).
// Running = each candidate uses the candidates of its class up to and including itself,
// started from a prior (prior_weight pseudo-candidates at the first candidate's own value,
// with a class-typical spread), optionally forgetting with time constant
// forgetting_seconds. Running keys depend only on the phonemes and audio, never on when
// they arrived, so the streaming estimator and the offline function agree exactly.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "coarticulation/vocabulary/phoneme.h"
#include "feature_frame.h"
#include "phoneme_measurer.h"
#include "running_stats.h"

namespace jali {

enum class StatsMode { Global, Running };

struct JaliKey {
  MediaTime t;
  float ja = 0.45f;
  float li = 0.45f;
};

struct JaliEstimatorConfig {
  bool secondary_stress_counts = true;  // CMUdict stress 2 is lexical stress too
  // LI of a vowel: weight of F0 against intensity in the z-score (Table 2: "intensity/pitch").
  double lip_pitch_weight = 0.5;
  // Running prior: weight in pseudo-candidates, and the spread assumed around the first
  // candidate (about a "normal" vs "emphatic" step: 4 dB, 15 % of F0).
  double prior_weight = 3.0;
  double prior_intensity_stdev_db = 4.0;
  double prior_pitch_stdev_ratio = 0.15;
  double prior_hf_stdev_db = 4.0;
  // Forgetting: 0 = remember everything; else weights decay as exp(-dt / forgetting_seconds).
  double forgetting_seconds = 0.0;
  // Floors on the stdev so a very even speaker's tiny differences are not blown up.
  double min_intensity_stdev_db = 1.0;
  double min_pitch_stdev_ratio = 0.02;
  double min_hf_stdev_db = 1.0;
  // Values before the first candidate (= the map at the mean).
  float initial_ja = 0.45f;
  float initial_li = 0.45f;
  // Animator overrides (`--ja`, `--li`): when set, every key carries them.
  std::optional<float> ja_override;
  std::optional<float> li_override;

  void validate() const;  // throws std::invalid_argument
};

// Statistics of the three candidate classes (vowel pitch kept apart from intensity).
struct JaliClassStats {
  RunningStats vowel_intensity;
  RunningStats vowel_pitch;
  RunningStats fricative_hf;
  RunningStats plosive_hf;
};

enum class CandidateKind : std::uint8_t { None, Vowel, Fricative, Plosive };

// §4.3's candidate rule for events[i]; `next_known` = events[i + 1] exists or the
// sequence is complete. Returns nullopt when it depends on a phoneme not yet known.
std::optional<CandidateKind> candidate_kind(std::span<const PhonemeEvent> events, std::size_t i,
                                            bool next_known, const JaliEstimatorConfig& config) noexcept;

// Streaming estimator, Running statistics (or fixed ones, for the offline Global mode).
// One thread. Sized at construction; push/poll never allocate.
class JaliEstimator {
 public:
  explicit JaliEstimator(const JaliEstimatorConfig& config, double frame_step = 0.01,
                         std::size_t phoneme_capacity = 512, double history_seconds = 30.0);
  // Global mode: map against these statistics instead of running ones.
  JaliEstimator(const JaliEstimatorConfig& config, const JaliClassStats& fixed, double frame_step = 0.01,
                std::size_t phoneme_capacity = 512, double history_seconds = 30.0);

  // Phonemes in time order (start not decreasing). false = refused and counted (queue
  // full, or out of order).
  bool push_phoneme(const PhonemeEvent& event) noexcept;
  void push_frames(std::span<const FeatureFrame> frames) noexcept;
  void end_stream() noexcept;

  // Keys that became final, in time order; what does not fit waits for the next poll().
  std::size_t poll(std::span<JaliKey> out) noexcept;

  // The held values (after the last key polled).
  float ja() const noexcept;
  float li() const noexcept;
  const JaliClassStats& stats() const noexcept { return stats_; }
  std::int64_t refused_phonemes() const noexcept { return refused_; }
  // The running measurement of a phoneme (partial until its audio is analysed).
  PhonemeMeasurement measure(const PhonemeEvent& e) noexcept { return measurer_.measure(e.start, e.end); }

 private:
  const PhonemeEvent& event(std::int64_t i) const noexcept {
    return events_[static_cast<std::size_t>(i) % events_.size()];
  }
  std::optional<CandidateKind> kind_of(std::int64_t i) const noexcept;
  double z(RunningStats& s, double x, double prior_sd, double min_sd, MediaTime t, double& last_t) noexcept;

  JaliEstimatorConfig config_;
  bool fixed_ = false;
  JaliClassStats stats_;
  double last_t_[4] = {0, 0, 0, 0};
  PhonemeMeasurer measurer_;
  std::vector<PhonemeEvent> events_;
  std::int64_t pushed_ = 0, resolved_ = 0, refused_ = 0;
  bool ended_ = false;
  float ja_, li_;
};

// The held values at time t: the last key at or before t (keys in time order); before the
// first key the initial values (or the overrides).
JaliKey jali_at(std::span<const JaliKey> keys, MediaTime t, const JaliEstimatorConfig& config) noexcept;

// Offline: keys for a whole clip (frames from FeatureExtractor, events in time order).
std::vector<JaliKey> estimate_jali_keys(std::span<const PhonemeEvent> events,
                                        std::span<const FeatureFrame> frames, StatsMode mode,
                                        const JaliEstimatorConfig& config);

}  // namespace jali
