#pragma once
// Transcript alignment (`jali render AUDIO --transcript FILE | --text "..."`): a known phoneme
// sequence, grouped in words, is given times against the audio by pocketsphinx.
//
// Method (Debian pocketsphinx 0.8+5prealpha has no alignment API; corpus README, "pocketsphinx
// ... for phone timing"): a finite-state grammar that accepts exactly the phone sequence, each
// phone a one-phone "word", with an optional silence before, between and after words; decoded
// with wide beams (widened and retried if the search ends off the grammar's final state), no
// filler insertion, silence removal off, seeded dither, batch cepstral mean over the whole clip.
// The per-"word" segmentation gives the phone boundaries on the 10 ms frame grid; each boundary
// is placed between the centres of the two analysis windows (frame_boundary_seconds).
// Measured figures: docs/recognition.md.
//
// Phonemes the acoustic model lacks are aligned as their nearest model phone (to_arpabet: IX as
// IH; breath as silence) and keep their own identity in the result.
//
// Load/configuration time only (allocates, loads the model, ~0.1-1 s per clip). Throws
// RecognizerError when the model is missing or the search cannot reach the end of the sequence,
// std::invalid_argument for an empty sequence.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/aligned_speech.h"
#include "coarticulation/vocabulary/audio_clip.h"
#include "coarticulation/vocabulary/progress.h"
#include "runtime/speech/espeak_g2p.h"
#include "runtime/speech/pocketsphinx_decoder.h"

namespace jali::speech {

// One word of the sequence to align. Pauses are not listed: the aligner finds them.
struct AlignmentWord {
  std::string text;
  std::vector<StressedPhoneme> phonemes;  // may be empty (a word with no sound of its own)
  bool destressed = false;                // de-stressed function word (copied to the result)
};

struct AlignmentConfig {
  PocketsphinxModel model;
  // Beam widths tried in order until the search reaches the grammar's final state
  // (-beam, -pbeam and -wbeam together; values from the corpus tool ps_align.py).
  std::vector<std::string> beams = {"1e-100", "1e-150", "1e-200", "1e-300"};
  // Place boundaries between analysis-window centres (true) or at frame starts (false: what
  // pocketsphinx prints). Kept switchable so the measurement in docs/recognition.md can be rerun.
  bool centre_boundaries = true;
};

// How well the aligned sequence matched the audio, for a caller that wants to warn.
struct AlignmentQuality {
  std::string beam;  // the beam width that reached the end
  int frames = 0;    // 10 ms frames decoded
  // Mean acoustic score per frame of the aligned path, in natural log units relative to the
  // best-scoring model state of each frame (pocketsphinx normalizes every frame to its best
  // state): 0 is the best any path could do; the more negative, the worse the sequence fits.
  double acoustic_score_per_frame = 0.0;
};

// The words with times: every phoneme gets [start, end); pauses found between words become
// Silence events; the result covers 0 .. clip duration contiguously (AlignedSpeech
// guarantees), words[i] spans its phonemes (a word without phonemes gets an empty interval at
// its place), notation "arpabet".
// Progress: stage "aligning" (no fraction: one search over the whole clip) before each beam.
AlignedSpeech align_phonemes(const AudioClip& clip, std::span<const AlignmentWord> words,
                             const AlignmentConfig& config = {}, const ProgressCallback& progress = {},
                             AlignmentQuality* quality = nullptr);

// The G2P result of tts's text_to_phonemes (runtime/speech/espeak_g2p.h) aligned to the clip.
// Mnemonics espeak-ng spoke that have no phoneme of ours (PlannedWord::unmapped) are not in the
// sequence; the CLI should report them.
AlignedSpeech align_transcript(const AudioClip& clip, std::span<const PlannedWord> words,
                               const AlignmentConfig& config = {}, const ProgressCallback& progress = {},
                               AlignmentQuality* quality = nullptr);

// Convenience: text -> text_to_phonemes -> align_transcript.
AlignedSpeech align_text(const AudioClip& clip, std::string_view text, const AlignmentConfig& config = {},
                         const G2POptions& g2p = {}, const ProgressCallback& progress = {},
                         AlignmentQuality* quality = nullptr);

// The words of an aligned result as the input of align_phonemes (phonemes of each word in
// order, pauses left out): re-aligning a TextGrid's own sequence.
std::vector<AlignmentWord> alignment_words(const AlignedSpeech& speech);

}  // namespace jali::speech
