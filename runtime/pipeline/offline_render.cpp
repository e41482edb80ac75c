#include "runtime/pipeline/offline_render.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "analysis/analyse_clip.h"
#include "coarticulation/constraint_audit.h"
#include "coarticulation/motion_curve.h"
#include "coarticulation/notation.h"
#include "coarticulation/offline_render.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/pipeline/jali_field.h"
#include "runtime/pipeline/phonemes_ahead.h"

namespace jali {

namespace {

// Phonemes may run a little past the audio (aligners round to their frame); more than this and
// the two files do not belong together.
constexpr double kMaxPhonemeOverrun = 0.5;
constexpr std::size_t kBlock = 4096;

std::vector<ChannelKey> to_channel_keys(const std::vector<Key>& keys) {
  std::vector<ChannelKey> out;
  out.reserve(keys.size());
  for (const Key& k : keys) out.push_back({k.t.seconds, k.value, k.slope_in, k.slope_out});
  return out;
}

std::string describe_failure(const AuditFailure& f, std::span<const PhonemeEvent> events) {
  static constexpr const char* kWhich[] = {"bilabial", "labiodental", "sibilant"};
  const PhonemeEvent& e = events[f.event];
  char buf[192];
  std::snprintf(buf, sizeof buf, "%s %s at %.3f s (event %zu): value %.3f, bound %.3f",
                kWhich[static_cast<int>(f.which)], std::string(apple_symbol(e.phoneme)).c_str(),
                f.t.seconds, f.event, f.value, f.bound);
  return buf;
}

}  // namespace

RenderResult render_aligned_speech(const AudioClip& clip, const AlignedSpeech& speech,
                                   const RenderOptions& options) {
  const double audio_seconds = clip.duration_seconds();
  if (!speech.phonemes.empty() &&
      speech.phonemes.back().end.seconds > audio_seconds + kMaxPhonemeOverrun) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the phonemes end at %.3f s but the audio lasts %.3f s: do the files belong together?",
                  speech.phonemes.back().end.seconds, audio_seconds);
    throw InputError(buf);
  }

  RenderResult r;
  r.fps = options.fps;
  r.duration = audio_seconds;
  r.word_count = speech.words.size();
  for (const PhonemeEvent& e : speech.phonemes) {
    if (is(e.phoneme, kPause)) continue;
    ++r.phoneme_count;
    r.speech_seconds += e.end - e.start;
  }

  // JA/LI keys. Global statistics need the whole clip first (as the paper's Praat pass did);
  // running ones are what the pipeline computes as it goes — the same function gives them here
  // for the curves output.
  PipelineConfig config;
  config.sample_rate = clip.sample_rate;
  config.fps = options.fps;
  config.latency = std::nullopt;  // offline: every frame final
  config.stats = options.stats;
  config.audio_driven_jali = options.audio_driven_jali;
  config.ja_override = options.ja_override;
  config.li_override = options.li_override;
  std::vector<JaliKey> keys;
  if (options.audio_driven_jali) {
    // One streaming pass (no whole-clip peak), exactly what the pipeline's own extractor sees,
    // so running-statistics keys here equal the streamed ones.
    FeatureConfig feature_config;
    feature_config.sample_rate = clip.sample_rate;
    AnalysisSummary analysis;
    const std::vector<FeatureFrame> features =
        analyse_clip(clip.samples, feature_config, /*whole_clip_peak=*/false, &analysis);
    r.hf_band_hz = std::array<double, 2>{analysis.hf_low_hz, analysis.hf_high_hz};
    keys = estimate_jali_keys(speech.phonemes, features, options.stats, config.estimator);
    config.fixed_keys = keys;
    r.jali_source = options.stats == StatsMode::Global ? "audio-driven (global statistics)"
                                                       : "audio-driven (running statistics)";
  } else {
    r.jali_source = "constant (paper Fig. 4)";
  }
  if (options.ja_override || options.li_override) r.jali_source += ", with override";

  // Frames: the streaming pipeline fed the whole file, phonemes a few seconds ahead of the audio.
  VoicePipeline pipeline(config);
  stream_complete(pipeline, clip.samples, clip.sample_rate, speech.phonemes, kBlock, r.frames);
  r.counters = pipeline.counters();
  for (const Frame& f : r.frames) {
    r.mean_ja += f.ja;
    r.mean_li += f.li;
  }
  if (!r.frames.empty()) {
    r.mean_ja /= static_cast<double>(r.frames.size());
    r.mean_li /= static_cast<double>(r.frames.size());
  }

  // Articulations and sparse curves: the same solver, kept whole for the writers.
  const VisemeTable& table = VisemeTable::defaults();
  const OfflineRender model = render_offline(speech.phonemes, config.model, table);
  r.articulations = model.articulations;
  for (int v = 0; v < kVisemeCount; ++v) {
    r.channels.push_back({std::string(kVisemeNames[v]), to_channel_keys(model.curves.visemes[v].keys())});
    r.viseme_key_count += r.channels.back().keys.size();
  }
  std::vector<FieldKey> ja_keys, li_keys;
  for (const JaliKey& k : keys) {
    ja_keys.push_back({k.t.seconds, k.ja});
    li_keys.push_back({k.t.seconds, k.li});
  }
  const float ja0 = options.audio_driven_jali ? config.estimator.initial_ja : config.ja_default;
  const float li0 = options.audio_driven_jali ? config.estimator.initial_li : config.li_default;
  r.channels.push_back({"ja", options.ja_override
                                  ? std::vector<ChannelKey>{{0.0, *options.ja_override, 0.0, 0.0}}
                                  : field_ramp_keys(ja_keys, ja0, config.jali_ramp)});
  r.channels.push_back({"li", options.li_override
                                  ? std::vector<ChannelKey>{{0.0, *options.li_override, 0.0, 0.0}}
                                  : field_ramp_keys(li_keys, li0, config.jali_ramp)});
  r.ja_key_count = r.channels[kVisemeCount].keys.size();
  r.li_key_count = r.channels[kVisemeCount + 1].keys.size();

  if (options.audit) {
    // Sample the rendered frames themselves (nearest frame at or before t would blur the
    // midpoint by up to a frame), so evaluate the curves exactly at each midpoint with the
    // same JA the frames used.
    FieldRamp ja_curve(ja0, config.jali_ramp);
    std::size_t next = 0;
    auto sample = [&](MediaTime t, Frame& f) {
      while (next < keys.size() && keys[next].t.seconds <= t.seconds) {
        ja_curve.key(keys[next].t.seconds, keys[next].ja);
        ++next;
      }
      const float ja = options.ja_override.value_or(ja_curve.value(t.seconds));
      model.curves.sample(t, ja, 0.0f, f);
    };
    const AuditReport report = audit_constraints(speech.phonemes, table, sample);
    AuditSummary summary;
    summary.rows.push_back({"constraint 1: bilabials close the lips", report.bilabial.satisfied,
                            report.bilabial.checked});
    summary.rows.push_back({"constraint 2: labiodentals lip to teeth", report.labiodental.satisfied,
                            report.labiodental.checked});
    summary.rows.push_back({"constraint 3: sibilants narrow the jaw", report.sibilant.satisfied,
                            report.sibilant.checked});
    for (const AuditFailure& f : report.failures) summary.misses.push_back(describe_failure(f, speech.phonemes));
    r.audit = std::move(summary);
  }
  return r;
}

}  // namespace jali
