#include "runtime/pipeline/speech_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace jali {

namespace {

constexpr double kFrameSeconds = 0.01;
constexpr double kSilenceDb = -120.0;

bool is_pause(Phoneme p) { return p == Phoneme::Silence || p == Phoneme::Breath; }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return kSilenceDb;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f s", s);
  return b;
}

}  // namespace

AudioLevels::AudioLevels(const AudioClip& clip, const SpeechFitConfig& config) : config_(config) {
  if (clip.sample_rate <= 0 || clip.samples.empty()) return;
  const auto frame = static_cast<std::size_t>(std::max(1.0, std::round(clip.sample_rate * kFrameSeconds)));
  frame_seconds_ = static_cast<double>(frame) / clip.sample_rate;
  const std::size_t n = clip.samples.size() / frame;
  level_.resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    double sum = 0.0;
    for (std::size_t i = f * frame; i < (f + 1) * frame; ++i) {
      const double x = std::isfinite(clip.samples[i]) ? clip.samples[i] : 0.0;
      sum += x * x;
    }
    const double ms = sum / static_cast<double>(frame);
    level_[f] = ms > 0.0 ? std::max(kSilenceDb, 10.0 * std::log10(ms)) : kSilenceDb;
  }
  floor_ = percentile(level_, 0.05);
  speech_ = percentile(level_, 0.95);
}

bool AudioLevels::sounding(std::size_t f) const noexcept {
  return level_[f] >= speech_ - config_.sound_range_db && level_[f] >= floor_ + config_.floor_margin_db;
}

bool AudioLevels::silent(std::size_t f) const noexcept {
  return level_[f] <= floor_ + config_.floor_margin_db || level_[f] < speech_ - config_.silence_range_db;
}

double AudioLevels::sounding_seconds(double start, double end) const noexcept {
  double s = 0.0;
  const auto first = static_cast<std::size_t>(std::max(0.0, std::floor(start / frame_seconds_)));
  for (std::size_t f = first; f < level_.size() && centre(f) < end; ++f)
    if (centre(f) >= start && sounding(f)) s += frame_seconds_;
  return s;
}

SpeechFit measure_speech_fit(const AudioClip& clip, const AlignedSpeech& speech,
                             const SpeechFitConfig& config) {
  SpeechFit fit;
  const AudioLevels levels(clip, config);
  const std::size_t n = levels.frames();
  if (n == 0) return fit;
  fit.noise_floor_db = levels.noise_floor_db();
  fit.speech_level_db = levels.speech_level_db();
  auto centre = [&](std::size_t f) { return levels.centre(f); };

  for (const PhonemeEvent& e : speech.phonemes) {
    if (is_pause(e.phoneme)) continue;
    fit.last_speech_end = std::max(fit.last_speech_end, e.end.seconds);
    ++fit.speech_phonemes;
  }
  const double frame_s = levels.frame_seconds();
  for (std::size_t f = 0; f < n; ++f) {
    if (!levels.sounding(f)) continue;
    fit.last_sound_end = centre(f) + frame_s / 2;
    fit.sound_seconds += frame_s;
    if (centre(f) >= fit.last_speech_end) fit.sound_after_speech += frame_s;
  }

  // Silent frames under speech phonemes, in runs; a run ends at a frame that is not both.
  std::size_t e = 0;
  double run_start = -1.0, run = 0.0;
  auto end_run = [&] {
    if (run >= config.min_silent_stretch_seconds) {
      fit.speech_over_silence += run;
      if (fit.first_silent_speech < 0.0) fit.first_silent_speech = run_start;
    }
    run = 0.0;
    run_start = -1.0;
  };
  for (std::size_t f = 0; f < n; ++f) {
    const double t = centre(f);
    while (e < speech.phonemes.size() && speech.phonemes[e].end.seconds <= t) ++e;
    const bool under_speech = e < speech.phonemes.size() && speech.phonemes[e].start.seconds <= t &&
                              !is_pause(speech.phonemes[e].phoneme);
    if (under_speech && levels.silent(f)) {
      if (run_start < 0.0) run_start = t - frame_s / 2;
      run += frame_s;
    } else {
      end_run();
    }
  }
  end_run();

  for (const WordInterval& w : speech.words) {
    std::size_t frames = 0, quiet = 0;
    const auto first = static_cast<std::size_t>(std::max(0.0, std::floor(w.start.seconds / frame_s)));
    for (std::size_t f = first; f < n; ++f) {
      const double t = centre(f);
      if (t >= w.end.seconds) break;
      if (t < w.start.seconds) continue;
      ++frames;
      quiet += levels.silent(f);
    }
    if (frames > 0 && quiet * 5 >= frames * 4) fit.silent_words.push_back(w.text);
  }
  return fit;
}

std::vector<std::string> speech_fit_warnings(const SpeechFit& fit, const SpeechFitConfig& config) {
  std::vector<std::string> out;
  if (fit.sound_after_speech > config.trailing_sound_seconds) {
    if (fit.last_speech_end <= 0.0)
      out.push_back("there are no speech phonemes, but the audio sounds for " +
                    seconds(fit.sound_after_speech) + ": is the phoneme source for this audio?");
    else
      out.push_back("the phonemes end at " + seconds(fit.last_speech_end) + " but the audio sounds for " +
                    seconds(fit.sound_after_speech) + " more (up to " + seconds(fit.last_sound_end) +
                    "): do they belong to this audio?");
  }
  if (fit.speech_over_silence > config.silent_speech_seconds) {
    std::string line = seconds(fit.speech_over_silence) +
                       " of speech phonemes lie over silence (the audio at its noise floor), the first at " +
                       seconds(fit.first_silent_speech);
    if (!fit.silent_words.empty()) {
      line += "; words over silence:";
      for (std::size_t i = 0; i < fit.silent_words.size() && i < 5; ++i)
        line += " '" + fit.silent_words[i] + "'";
      if (fit.silent_words.size() > 5)
        line += " and " + std::to_string(fit.silent_words.size() - 5) + " more";
    }
    line += ": do the phonemes fit the audio?";
    out.push_back(line);
  }
  return out;
}

}  // namespace jali
