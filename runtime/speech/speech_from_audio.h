#pragma once
// Aligned speech from the audio alone (`jali render AUDIO` with no --phonemes / --transcript /
// --text): what is said is recognized, then aligned as a transcript would be.
//
//  1. Words: WordRecognizer (n-gram search, word_recognizer.h) gives words, their times, the
//     pronunciation it matched and a lattice posterior.
//  2. Stress and function words: each recognized word through espeak-ng's G2P (as --text
//     does); its lexical stress is put on the dictionary pronunciation's vowels in order.
//  3. Phone times: the pronunciations aligned to the audio by the transcript aligner
//     (phone_alignment.h), which places phone boundaries better than the word search's frames.
//  4. Phone fallback: a word whose posterior is below min_posterior, and speech the word search
//     left without words, get the phones of an allphone decode of the clip (phone loop, no
//     words) over their span instead.
//
// Measured settings and their trade-off: docs/recognition.md, "Audio only".
//
// Load/configuration time (reads three model files, ~0.3 s) and CPU time about 1/8 of the
// audio's duration. Throws RecognizerError when a model file is missing.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "coarticulation/vocabulary/aligned_speech.h"
#include "coarticulation/vocabulary/audio_clip.h"
#include "coarticulation/vocabulary/progress.h"
#include "runtime/speech/phone_alignment.h"
#include "runtime/speech/word_recognizer.h"

namespace jali::speech {

enum class AudioOnlySource {
  Words,   // word recognition, alignment, phone fallback (the default)
  Phones,  // the allphone decode alone (no words, no stress)
};

struct AudioOnlyConfig {
  AudioOnlySource source = AudioOnlySource::Words;
  WordRecognizerConfig words;
  AlignmentConfig alignment;
  bool espeak_stress = true;           // step 2 (false: every vowel unstressed, no function words)
  double min_posterior = 0.2;          // step 4 below this posterior; 0 = never for recognized words
  bool fill_gaps = true;               // step 4 for speech between words that the search left empty
  double min_gap_seconds = 0.3;        // ... when the gap is at least this long
  double min_gap_sound_seconds = 0.1;  // ... and has this much sound (speech_fit.h's AudioLevels)
  // -lw of the allphone decode (steps 4, and source Phones): 0.7 gave better visemes than 2.0
  // (the lowest phone error rate) on the held-out speech (docs/recognition.md, "Audio only").
  double phone_language_weight = 0.7;
};

struct SpeechFromAudio {
  AlignedSpeech speech;               // notation "arpabet"; words = the recognized words kept
  std::vector<RecognizedWord> words;  // what the word search said (all of it)
  std::size_t fallback_words = 0;     // words replaced by phones (low posterior)
  std::size_t filled_gaps = 0;        // spans between words filled with phones
  bool aligned = false;               // step 3 succeeded (else the word search's own times)
};

// The settings of `jali render --recognizer`: comma-separated key=value pairs over `base`.
// Keys: source (words | phones), vocabulary (words, 0 = all), lw, beam, word-beam, phone-beam,
// max-hmms, flat-pass (yes | no), lattice (yes | no), min-posterior, fill-gaps (yes | no),
// phone-lw (the allphone decode's language weight).
// Throws std::invalid_argument naming an unknown key or a bad value.
AudioOnlyConfig parse_audio_only_settings(std::string_view settings, AudioOnlyConfig base = {});

// Progress stages: "loading the speech models", "recognizing words" (fraction), "recognizing
// phones", "aligning".
SpeechFromAudio speech_from_audio(const AudioClip& clip, const AudioOnlyConfig& config = {},
                                  const ProgressCallback& progress = {});

// The allphone decode of a whole clip as one utterance (batch cepstral mean; otherwise the
// live recognizer's settings, language weight `language_weight`): events contiguous from 0 to
// the clip's end, notation "arpabet", no words, stress unknown (stress_known false, as the
// live recognizer's). If `score_per_frame` is given, it gets the path's mean acoustic score per
// frame (natural log, as AlignmentQuality::acoustic_score_per_frame): what the best free phone
// sequence scores.
AlignedSpeech recognize_phones_offline(const AudioClip& clip, const PocketsphinxModel& model = {},
                                       double language_weight = 2.0, double* score_per_frame = nullptr);

}  // namespace jali::speech
