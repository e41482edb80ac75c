#pragma once
// Do the phonemes belong to this audio? Two checks that any phoneme source can fail (a
// TextGrid of another take, a transcript of another file, a recognizer that heard noise), made
// before rendering so that a mismatch is said instead of animated silently:
//  - sound after the phonemes: the last speech phoneme ends, yet the audio goes on sounding
//    (more than trailing_sound_seconds of frames above the sound threshold after it);
//  - speech over silence: speech phonemes lie over stretches where the audio is at its noise
//    floor (stretches of at least min_silent_stretch_seconds, more than
//    silent_speech_seconds in all).
//
// Levels: RMS of 10 ms frames in dB re full scale (-120 dB for digital silence). The noise
// floor is the 5th percentile of the frame levels, the speech level the 95th; a frame sounds
// when it is within sound_range_db of the speech level and at least floor_margin_db above the
// floor, and is silent when it is within floor_margin_db of the floor or more than
// silence_range_db below the speech level. Between the two it counts as neither.
//
// Pure computation over the clip (allocates: the frame levels); not for real-time threads.
#include <string>
#include <vector>

#include "coarticulation/vocabulary/aligned_speech.h"
#include "coarticulation/vocabulary/audio_clip.h"

namespace jali {

struct SpeechFitConfig {
  double trailing_sound_seconds = 1.0;
  double min_silent_stretch_seconds = 0.25;  // stop closures and short gaps are shorter
  double silent_speech_seconds = 0.5;
  double floor_margin_db = 6.0;
  double sound_range_db = 30.0;
  double silence_range_db = 45.0;
};

// The frame levels of a clip and which frames sound or are silent (as above).
class AudioLevels {
 public:
  explicit AudioLevels(const AudioClip& clip, const SpeechFitConfig& config = {});

  std::size_t frames() const noexcept { return level_.size(); }
  double frame_seconds() const noexcept { return frame_seconds_; }
  double centre(std::size_t f) const noexcept { return (static_cast<double>(f) + 0.5) * frame_seconds_; }
  double level_db(std::size_t f) const noexcept { return level_[f]; }
  double noise_floor_db() const noexcept { return floor_; }
  double speech_level_db() const noexcept { return speech_; }
  bool sounding(std::size_t f) const noexcept;
  bool silent(std::size_t f) const noexcept;
  // Seconds of sounding frames whose centre lies in [start, end).
  double sounding_seconds(double start, double end) const noexcept;

 private:
  SpeechFitConfig config_;
  std::vector<double> level_;
  double frame_seconds_ = 0.01;
  double floor_ = -120.0;
  double speech_ = -120.0;
};

struct SpeechFit {
  double noise_floor_db = -120.0;
  double speech_level_db = -120.0;
  double last_speech_end = 0.0;           // end of the last non-pause phoneme (0: none)
  double sound_after_speech = 0.0;        // seconds of sounding frames after it
  double last_sound_end = 0.0;            // end of the last sounding frame
  double sound_seconds = 0.0;             // sounding frames in all
  std::size_t speech_phonemes = 0;        // non-pause phonemes
  double speech_over_silence = 0.0;       // seconds, summed over the stretches counted
  double first_silent_speech = -1.0;      // start of the first such stretch (-1: none)
  std::vector<std::string> silent_words;  // words (text) mostly over silence, in order
};

SpeechFit measure_speech_fit(const AudioClip& clip, const AlignedSpeech& speech,
                             const SpeechFitConfig& config = {});

// One line per failed check (empty when the speech fits), e.g. "the phonemes end at 2.10 s but
// the audio sounds for 3.52 s more (to 5.80 s): do they belong to this audio?".
std::vector<std::string> speech_fit_warnings(const SpeechFit& fit, const SpeechFitConfig& config = {});

}  // namespace jali
