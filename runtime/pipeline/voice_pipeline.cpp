#include "runtime/pipeline/voice_pipeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "analysis/feature_extractor.h"
#include "coarticulation/coarticulator.h"
#include "coarticulation/smoothstep.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "runtime/pipeline/analysis_tables.h"
#include "runtime/pipeline/jali_field.h"

namespace jali {

namespace {

// Audio is analysed in chunks of at most this many samples, so the feature scratch buffer
// has a fixed size whatever block sizes a caller pushes.
constexpr std::size_t kChunk = 1024;
// What the model must wait for beyond the longest onset. Every rule of the solver looks at the
// next phoneme, and an aligner delivers a phoneme only at its end, so a frame can wait for the
// end of the phoneme after next: a long word's phonemes (the solver searches up to
// CoarticulationSolver::kMaxSearch along a word) or a pause that follows. 0.8 s covers a long
// word at conversational rate and pauses up to about half a second (the dev corpus' longest
// context wait is 1.14 s in festival_kal_bilabial: a frame at 1.62 s waits for the final pause
// that ends at 2.75 s). Longer pauses after a word make streamed frames provisional (counted).
constexpr double kContextAllowance = 0.8;

struct PhonemeSpan {
  double start = 0.0;
  double end = 0.0;
  bool pause = false;
};

// A JA or LI override over the source value (audio-driven curve or default). A change crossfades
// with a smoothstep from the value shown at t0 to the new goal (the override, or the source on
// release), so the field never jumps; before any change the goal applies as it is.
class OverrideBlend {
 public:
  OverrideBlend(std::optional<float> initial, double ramp) : target_(initial), ramp_(ramp, 0.0f) {}
  void set(std::optional<float> target, double t0, float shown) noexcept {
    target_ = target;
    ramp_.start(t0, shown);
  }
  float value(double t, float source) const noexcept { return ramp_.value(t, target_.value_or(source)); }

 private:
  std::optional<float> target_;
  SmoothstepRamp ramp_;
};

bool valid_field_value(std::optional<float> v) {
  return !v || (std::isfinite(*v) && *v >= 0.0f && *v <= 1.0f);
}

}  // namespace

struct VoicePipeline::Impl {
  explicit Impl(const PipelineConfig& c)
      : config(validated(c)),
        table(c.visemes ? *c.visemes : VisemeTable::defaults()),
        features(feature_config(c)),
        coarticulator(c.model, table, c.max_pending_phonemes, 256,
                      /*preview=*/c.latency.has_value() && c.preview_provisional),
        ja(initial_ja(c), c.jali_ramp),
        li(initial_li(c), c.jali_ramp),
        ja_control(c.ja_override, c.jali_ramp),
        li_control(c.li_override, c.jali_ramp) {
    feature_scratch.resize(features.max_frames(kChunk) + features.max_flush_frames());
    key_scratch.resize(64);
    phonemes.resize(c.max_pending_phonemes + 1);
    if (uses_estimator()) estimator.emplace(c.estimator, c.fps > 0 ? features.config().step : 0.01,
                                            c.max_pending_phonemes);
  }

  static PipelineConfig validated(const PipelineConfig& c) {
    if (c.sample_rate < 8000 || c.sample_rate > 192000)
      throw std::invalid_argument("pipeline: sample rate must be 8000..192000 Hz");
    if (!(c.fps > 0.0 && c.fps <= 1000.0)) throw std::invalid_argument("pipeline: fps must be in (0, 1000]");
    if (c.latency && !(*c.latency >= 0.0 && *c.latency <= 10.0))
      throw std::invalid_argument("pipeline: latency must be 0..10 s");
    if (!(c.jali_ramp > 0.0)) throw std::invalid_argument("pipeline: jali_ramp must be > 0");
    if (!(c.max_slew_per_second > 0.0)) throw std::invalid_argument("pipeline: max_slew_per_second must be > 0");
    if (c.max_pending_phonemes < 32) throw std::invalid_argument("pipeline: max_pending_phonemes must be >= 32");
    c.model.validate();
    c.estimator.validate();
    return c;
  }
  static FeatureConfig feature_config(const PipelineConfig& c) {
    FeatureConfig f;
    f.sample_rate = c.sample_rate;
    f.table_interner = &shared_analysis_tables();  // one copy of the tables for every stream
    return f;
  }
  static float initial_ja(const PipelineConfig& c) {
    return c.audio_driven_jali ? c.estimator.initial_ja : c.ja_default;
  }
  static float initial_li(const PipelineConfig& c) {
    return c.audio_driven_jali ? c.estimator.initial_li : c.li_default;
  }
  bool uses_estimator() const { return config.audio_driven_jali && config.stats == StatsMode::Running; }
  bool uses_fixed_keys() const { return config.audio_driven_jali && config.stats == StatsMode::Global; }

  double audio_seconds() const { return static_cast<double>(samples) / config.sample_rate; }
  double frame_time(std::uint64_t k) const { return static_cast<double>(k) / config.fps; }

  void analyse(std::span<const float> chunk) noexcept {
    const std::size_t n = features.process(chunk, feature_scratch);
    samples += chunk.size();
    if (estimator && n > 0) estimator->push_frames(std::span(feature_scratch.data(), n));
    poll_keys();
  }

  void poll_keys() noexcept {
    if (!estimator) return;
    for (;;) {
      // Keys wait in the ring until the frames reach them (they are applied at their own time).
      const std::size_t room = key_scratch.size() - pending_keys;
      if (room == 0) break;
      std::array<JaliKey, 16> got{};
      const std::size_t n = estimator->poll(std::span(got.data(), std::min(room, got.size())));
      for (std::size_t i = 0; i < n; ++i)
        key_scratch[(key_head + pending_keys++) % key_scratch.size()] = got[i];
      if (n < got.size()) break;
    }
  }

  // Applies every JA/LI key at or before t; returns whether no key at or before t can still come.
  bool advance_field(double t) noexcept {
    if (uses_fixed_keys()) {
      while (fixed_cursor < config.fixed_keys.size() && config.fixed_keys[fixed_cursor].t.seconds <= t)
        apply(config.fixed_keys[fixed_cursor++]);
      return true;
    }
    if (!estimator) return true;
    while (pending_keys > 0 && key_scratch[key_head].t.seconds <= t) {
      apply(key_scratch[key_head]);
      key_head = (key_head + 1) % key_scratch.size();
      --pending_keys;
    }
    if (pending_keys > 0) return true;  // a later key is already known: all before it were polled
    return field_settled(t);
  }

  void apply(const JaliKey& k) noexcept {
    ja.key(k.t.seconds, k.ja);
    li.key(k.t.seconds, k.li);
    ++counters.jali_keys;
  }

  // The estimator makes a key for a candidate once the candidate's audio is analysed and its
  // neighbours are known (§4.3 candidates are stressed vowels and the fricatives/plosives next
  // to them). So all keys at or before t exist once every phoneme starting at or before t is
  // known, measured (frames past its end) and has its successor known; a pause needs neither.
  bool field_settled(double t) noexcept {
    if (finished) return true;
    while (phoneme_count > 1 && phonemes[(phoneme_head + 1) % phonemes.size()].start <= t) {
      phoneme_head = (phoneme_head + 1) % phonemes.size();
      --phoneme_count;
    }
    if (phoneme_count == 0) return false;
    const PhonemeSpan& last = phonemes[phoneme_head];
    if (last.start > t) return false;  // nothing known at t yet (before the first phoneme)
    const bool successor_known = phoneme_count > 1;
    const double measured_until = features.analysed_until().seconds - features.config().step;
    if (last.pause) return measured_until > previous_end;
    return successor_known && measured_until > last.end;
  }

  void note_phoneme(const PhonemeEvent& e) noexcept {
    if (phoneme_count == phonemes.size()) {  // never: the solver refuses before this fills
      phoneme_head = (phoneme_head + 1) % phonemes.size();
      --phoneme_count;
    }
    if (phoneme_count > 0) previous_end = phonemes[(phoneme_head + phoneme_count - 1) % phonemes.size()].end;
    phonemes[(phoneme_head + phoneme_count++) % phonemes.size()] = {e.start.seconds, e.end.seconds,
                                                                    is(e.phoneme, kPause)};
  }

  // Computes frame k. Returns whether it is final (equal to what complete input would give).
  bool compute(std::uint64_t k, Frame& f) noexcept {
    const double t = frame_time(k);
    const bool field_final = advance_field(t);
    const float ja_now = ja_control.value(t, ja.value(t));
    const float li_now = li_control.value(t, li.value(t));
    f = Frame{};
    f.index = k;
    f.stream = config.stream_id;
    const bool model_final = coarticulator.sample(MediaTime{t}, ja_now, li_now, f);
    return field_final && model_final;
  }

  // A live override change starts at the last released frame (what the face shows now); before
  // the first frame there is nothing to blend from, so it applies at once.
  void change_override(OverrideBlend& blend, std::optional<float> v, bool jaw_field) noexcept {
    if (!have_previous) {
      blend.set(v, -std::numeric_limits<double>::infinity(), 0.0f);
      return;
    }
    blend.set(v, frame_time(next_frame - 1), jaw_field ? previous.ja : previous.li);
  }

  // Continuity: limit how far a channel moves from the previous released frame.
  void limit_slew(Frame& f) noexcept {
    if (!have_previous) return;
    const float step = static_cast<float>(config.max_slew_per_second / config.fps);
    bool changed = false;
    auto clamp = [&](float& v, float prev) {
      const float lo = prev - step, hi = prev + step;
      if (v < lo) { v = lo; changed = true; }
      else if (v > hi) { v = hi; changed = true; }
    };
    for (int i = 0; i < kVisemeCount; ++i) clamp(f.visemes[i], previous.visemes[i]);
    clamp(f.jaw, previous.jaw);
    if (changed) ++counters.slew_limited_frames;
  }

  PipelineConfig config;
  const VisemeTable& table;
  FeatureExtractor features;
  StreamingCoarticulator coarticulator;
  std::optional<JaliEstimator> estimator;
  FieldRamp ja, li;
  OverrideBlend ja_control, li_control;
  bool muted = false;

  std::vector<FeatureFrame> feature_scratch;
  std::vector<JaliKey> key_scratch;  // ring of polled keys not yet reached by the frames
  std::size_t key_head = 0, pending_keys = 0;
  std::size_t fixed_cursor = 0;
  std::vector<PhonemeSpan> phonemes;  // ring: the phoneme at or before the next frame, and later
  std::size_t phoneme_head = 0, phoneme_count = 0;
  double previous_end = -std::numeric_limits<double>::infinity();

  std::uint64_t samples = 0;
  std::uint64_t next_frame = 0;
  bool finished = false;
  Frame previous;
  bool have_previous = false;
  PipelineCounters counters;
};

VoicePipeline::VoicePipeline(const PipelineConfig& config) : impl_(std::make_unique<Impl>(config)) {}
VoicePipeline::~VoicePipeline() = default;

bool VoicePipeline::push_phoneme(const PhonemeEvent& event) noexcept {
  Impl& p = *impl_;
  if (p.finished) {
    ++p.counters.phonemes_rejected;
    return false;
  }
  if (p.coarticulator.push(event) != CoarticulationSolver::PushResult::Accepted) {
    ++p.counters.phonemes_rejected;
    return false;
  }
  ++p.counters.phonemes_accepted;
  // Late: its articulation would have begun moving before frames already released.
  if (p.next_frame > 0 &&
      event.start.seconds - p.config.model.max_onset() < p.frame_time(p.next_frame - 1))
    ++p.counters.phonemes_late;
  if (p.estimator) p.estimator->push_phoneme(event);
  p.note_phoneme(event);
  p.poll_keys();
  return true;
}

void VoicePipeline::push_tentative(const PhonemeEvent& event, bool first) noexcept {
  Impl& p = *impl_;
  if (p.finished) return;
  if (first) p.coarticulator.clear_tentative();
  p.coarticulator.add_tentative(event);
}

void VoicePipeline::push_audio(std::span<const float> samples) noexcept {
  Impl& p = *impl_;
  if (p.finished) return;
  while (!samples.empty()) {
    const std::size_t n = std::min(samples.size(), kChunk);
    p.analyse(samples.first(n));
    samples = samples.subspan(n);
  }
  p.counters.nonfinite_samples = static_cast<std::uint64_t>(p.features.summary().nonfinite_samples);
}

void VoicePipeline::push_gap(std::uint64_t samples) noexcept {
  Impl& p = *impl_;
  if (p.finished) return;
  static const std::array<float, kChunk> silence{};
  p.counters.gap_samples += samples;
  while (samples > 0) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(samples, kChunk));
    p.analyse(std::span(silence.data(), n));
    samples -= n;
  }
}

void VoicePipeline::finish() noexcept {
  Impl& p = *impl_;
  if (p.finished) return;
  const std::size_t n = p.features.flush(p.feature_scratch);
  if (p.estimator) {
    if (n > 0) p.estimator->push_frames(std::span(p.feature_scratch.data(), n));
    p.estimator->end_stream();
  }
  p.coarticulator.finish();
  p.poll_keys();
  p.finished = true;
}

std::size_t VoicePipeline::pull_frames(std::span<Frame> out) noexcept {
  Impl& p = *impl_;
  std::size_t n = 0;
  const double audio_end = p.audio_seconds();
  while (n < out.size()) {
    const std::uint64_t k = p.next_frame;
    const double t = p.frame_time(k);
    if (t >= audio_end) break;  // a frame needs its audio, even at the end
    if (p.config.latency && !p.finished && t + *p.config.latency > audio_end) break;
    if (p.estimator && p.pending_keys == p.key_scratch.size()) p.poll_keys();
    Frame f;
    const bool final = p.compute(k, f);
    if (!final) {
      if (!p.config.latency && !p.finished) break;  // offline: wait until nothing can change it
      ++p.counters.provisional_frames;
    }
    if (p.muted) {
      f.visemes = {};
      f.jaw = 0.0f;
    }
    p.limit_slew(f);
    p.previous = f;
    p.have_previous = true;
    out[n++] = f;
    p.next_frame = k + 1;
    ++p.counters.frames;
    p.poll_keys();
  }
  p.counters.pulses_dropped = p.coarticulator.sampler().dropped();
  return n;
}

bool VoicePipeline::set_ja_override(std::optional<float> value) noexcept {
  if (!valid_field_value(value)) return false;
  impl_->change_override(impl_->ja_control, value, true);
  return true;
}

bool VoicePipeline::set_li_override(std::optional<float> value) noexcept {
  if (!valid_field_value(value)) return false;
  impl_->change_override(impl_->li_control, value, false);
  return true;
}

bool VoicePipeline::set_latency(double seconds) noexcept {
  Impl& p = *impl_;
  if (!p.config.latency || !(seconds >= 0.0 && seconds <= 10.0)) return false;
  p.config.latency = seconds;
  return true;
}

std::optional<double> VoicePipeline::latency() const noexcept { return impl_->config.latency; }

void VoicePipeline::set_muted(bool muted) noexcept { impl_->muted = muted; }

bool VoicePipeline::muted() const noexcept { return impl_->muted; }

MediaTime VoicePipeline::audio_time() const noexcept { return MediaTime{impl_->audio_seconds()}; }

double VoicePipeline::horizon() const noexcept {
  const Impl& p = *impl_;
  return p.config.model.max_onset() + kContextAllowance + p.features.latency_seconds() +
         2.0 * p.features.config().step;
}

const PipelineCounters& VoicePipeline::counters() const noexcept { return impl_->counters; }

}  // namespace jali
