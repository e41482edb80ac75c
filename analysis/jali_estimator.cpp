#include "jali_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "coarticulation/vocabulary/phoneme_classes.h"
#include "jali_map.h"

namespace jali {

namespace {

// A vowel the source knows no stress for (phone recognizer) counts as stressed: every vowel and
// the fricatives and plosives next to one are measured, so the field follows the voice's loudness
// and pitch instead of staying at its initial value.
bool stressed_vowel(const PhonemeEvent& e, const JaliEstimatorConfig& c) {
  return is(e.phoneme, kVowel) && (!e.stress_known || e.stress == Stress::Primary ||
                                   (c.secondary_stress_counts && e.stress == Stress::Secondary));
}

std::optional<CandidateKind> classify(const PhonemeEvent* prev, const PhonemeEvent& cur,
                                      const PhonemeEvent* next, bool next_known,
                                      const JaliEstimatorConfig& c) {
  if (is(cur.phoneme, kVowel)) return stressed_vowel(cur, c) ? CandidateKind::Vowel : CandidateKind::None;
  if (!is(cur.phoneme, kFricative | kPlosive)) return CandidateKind::None;
  const CandidateKind kind = is(cur.phoneme, kFricative) ? CandidateKind::Fricative : CandidateKind::Plosive;
  if (prev && stressed_vowel(*prev, c)) return kind;
  if (!next_known) return std::nullopt;
  if (next && stressed_vowel(*next, c)) return kind;
  return CandidateKind::None;
}

// A recognized vowel without a voiced frame is a misheard consonant or breath (the audio has no
// vowel there): it gives no key and no statistics. Aligned vowels are trusted (measured by their
// intensity alone when unvoiced).
bool measurable_vowel(const PhonemeEvent& e, const PhonemeMeasurement& m) {
  return m.intensity_db.count > 0 && (e.stress_known || m.f0_hz.count > 0);
}

void require(bool ok, const char* field, const char* expected) {
  if (!ok) throw std::invalid_argument(std::string("JaliEstimatorConfig.") + field + ": expected " + expected);
}

bool in_unit(std::optional<float> v) { return !v || (*v >= 0.0f && *v <= 1.0f); }

}  // namespace

void JaliEstimatorConfig::validate() const {
  require(lip_pitch_weight >= 0.0 && lip_pitch_weight <= 1.0, "lip_pitch_weight", "0 .. 1");
  require(prior_weight >= 0.0, "prior_weight", ">= 0");
  require(prior_intensity_stdev_db > 0.0 && prior_pitch_stdev_ratio > 0.0 && prior_hf_stdev_db > 0.0,
          "prior_*_stdev", "> 0");
  require(forgetting_seconds >= 0.0, "forgetting_seconds", ">= 0 (0 = no forgetting)");
  require(min_intensity_stdev_db > 0.0 && min_pitch_stdev_ratio > 0.0 && min_hf_stdev_db > 0.0,
          "min_*_stdev", "> 0");
  require(in_unit(ja_override), "ja_override", "0 .. 1");
  require(in_unit(li_override), "li_override", "0 .. 1");
}

std::optional<CandidateKind> candidate_kind(std::span<const PhonemeEvent> events, std::size_t i,
                                            bool next_known, const JaliEstimatorConfig& config) noexcept {
  const PhonemeEvent* prev = i > 0 ? &events[i - 1] : nullptr;
  const PhonemeEvent* next = i + 1 < events.size() ? &events[i + 1] : nullptr;
  return classify(prev, events[i], next, next_known || next != nullptr, config);
}

JaliEstimator::JaliEstimator(const JaliEstimatorConfig& config, double frame_step, std::size_t capacity,
                             double history_seconds)
    : config_(config),
      measurer_(frame_step, history_seconds),
      events_(std::max<std::size_t>(capacity, 4)),
      ja_(config.initial_ja),
      li_(config.initial_li) {
  config_.validate();
}

JaliEstimator::JaliEstimator(const JaliEstimatorConfig& config, const JaliClassStats& fixed, double frame_step,
                             std::size_t capacity, double history_seconds)
    : JaliEstimator(config, frame_step, capacity, history_seconds) {
  fixed_ = true;
  stats_ = fixed;
}

bool JaliEstimator::push_phoneme(const PhonemeEvent& e) noexcept {
  const bool ordered = pushed_ == 0 || e.start >= event(pushed_ - 1).start;
  // Keep the last resolved event too: it is the previous neighbour of the next one.
  const bool room = pushed_ - resolved_ + 1 < static_cast<std::int64_t>(events_.size());
  if (ended_ || !ordered || !room || !(e.end >= e.start)) {
    ++refused_;
    return false;
  }
  events_[static_cast<std::size_t>(pushed_) % events_.size()] = e;
  ++pushed_;
  return true;
}

void JaliEstimator::push_frames(std::span<const FeatureFrame> frames) noexcept { measurer_.push_frames(frames); }

void JaliEstimator::end_stream() noexcept {
  ended_ = true;
  measurer_.end_stream();
}

std::optional<CandidateKind> JaliEstimator::kind_of(std::int64_t i) const noexcept {
  const PhonemeEvent* prev = i > 0 ? &event(i - 1) : nullptr;
  const PhonemeEvent* next = i + 1 < pushed_ ? &event(i + 1) : nullptr;
  return classify(prev, event(i), next, ended_ || next != nullptr, config_);
}

double JaliEstimator::z(RunningStats& s, double x, double prior_sd, double min_sd, MediaTime t,
                        double& last_t) noexcept {
  if (!fixed_) {
    if (s.count() > 0 && config_.forgetting_seconds > 0.0)
      s.decay(std::exp(-std::max(0.0, t.seconds - last_t) / config_.forgetting_seconds));
    if (s.count() == 0 && config_.prior_weight > 0.0) s.seed(x, prior_sd, config_.prior_weight);
    s.add(x);
    last_t = t.seconds;
  }
  const double sd = std::max(s.stdev(), min_sd);
  return (x - s.mean()) / sd;
}

std::size_t JaliEstimator::poll(std::span<JaliKey> out) noexcept {
  std::size_t n = 0;
  while (resolved_ < pushed_ && n < out.size()) {
    const auto kind = kind_of(resolved_);
    if (!kind) break;  // depends on the next phoneme
    const PhonemeEvent& e = event(resolved_);
    if (*kind == CandidateKind::None) {
      ++resolved_;
      continue;
    }
    if (!measurer_.covers(e.end)) break;  // audio not analysed yet
    const PhonemeMeasurement m = measurer_.measure(e.start, e.end);
    bool keyed = false;
    if (*kind == CandidateKind::Vowel && measurable_vowel(e, m)) {
      const double zi = z(stats_.vowel_intensity, m.intensity_db.mean, config_.prior_intensity_stdev_db,
                          config_.min_intensity_stdev_db, e.start, last_t_[0]);
      double zl = zi;
      if (m.f0_hz.count > 0) {
        const double f0 = m.f0_hz.mean;
        const double mean_f0 = fixed_ ? stats_.vowel_pitch.mean() : f0;
        const double zp = z(stats_.vowel_pitch, f0, config_.prior_pitch_stdev_ratio * f0,
                            config_.min_pitch_stdev_ratio * (std::isnan(mean_f0) ? f0 : mean_f0), e.start,
                            last_t_[1]);
        if (std::isfinite(zp)) zl = (1.0 - config_.lip_pitch_weight) * zi + config_.lip_pitch_weight * zp;
      }
      ja_ = static_cast<float>(jali_value_from_z(zi));
      li_ = static_cast<float>(jali_value_from_z(zl));
      keyed = true;
    } else if (*kind != CandidateKind::Vowel && m.hf_intensity_db.count > 0) {
      const bool fric = *kind == CandidateKind::Fricative;
      const double zh = z(fric ? stats_.fricative_hf : stats_.plosive_hf, m.hf_intensity_db.mean,
                          config_.prior_hf_stdev_db, config_.min_hf_stdev_db, e.start, last_t_[fric ? 2 : 3]);
      li_ = static_cast<float>(jali_value_from_z(zh));
      keyed = true;
    }
    if (keyed) out[n++] = JaliKey{e.start, ja(), li()};
    ++resolved_;
  }
  return n;
}

float JaliEstimator::ja() const noexcept { return config_.ja_override ? *config_.ja_override : ja_; }
float JaliEstimator::li() const noexcept { return config_.li_override ? *config_.li_override : li_; }

JaliKey jali_at(std::span<const JaliKey> keys, MediaTime t, const JaliEstimatorConfig& config) noexcept {
  const auto it = std::upper_bound(keys.begin(), keys.end(), t,
                                   [](MediaTime x, const JaliKey& k) { return x < k.t; });
  if (it != keys.begin()) {
    JaliKey k = *std::prev(it);
    k.t = t;
    return k;
  }
  return JaliKey{t, config.ja_override ? *config.ja_override : config.initial_ja,
                 config.li_override ? *config.li_override : config.initial_li};
}

std::vector<JaliKey> estimate_jali_keys(std::span<const PhonemeEvent> events,
                                        std::span<const FeatureFrame> frames, StatsMode mode,
                                        const JaliEstimatorConfig& config) {
  config.validate();
  const double step = frames.size() >= 2 ? frames[1].t - frames[0].t : 0.01;
  const double duration = frames.empty() ? 0.0 : frames.back().t.seconds + step;
  const double history = duration + 1.0;  // offline: hold every frame
  std::vector<JaliKey> keys(events.size());

  auto run = [&](JaliEstimator& est) {
    est.push_frames(frames);
    for (const auto& e : events) est.push_phoneme(e);
    est.end_stream();
    keys.resize(est.poll(keys));
  };

  if (mode == StatsMode::Running) {
    JaliEstimator est(config, step, events.size() + 2, history);
    run(est);
    return keys;
  }
  // Global: statistics over every candidate of the clip first (paper §4.3), then the keys.
  JaliClassStats stats;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto kind = candidate_kind(events, i, true, config);
    if (!kind || *kind == CandidateKind::None) continue;
    const auto m = measure_frames(frames, events[i].start, events[i].end, true);
    if (*kind == CandidateKind::Vowel) {
      if (measurable_vowel(events[i], m)) {
        stats.vowel_intensity.add(m.intensity_db.mean);
        if (m.f0_hz.count > 0) stats.vowel_pitch.add(m.f0_hz.mean);
      }
    } else if (m.hf_intensity_db.count > 0) {
      (*kind == CandidateKind::Fricative ? stats.fricative_hf : stats.plosive_hf).add(m.hf_intensity_db.mean);
    }
  }
  JaliEstimator est(config, stats, step, events.size() + 2, history);
  run(est);
  return keys;
}

}  // namespace jali
