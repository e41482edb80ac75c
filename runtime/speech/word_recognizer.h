#pragma once
// Offline word recognition (`jali render AUDIO` without a phoneme source): pocketsphinx's
// n-gram search with the shipped word language model (en-us.lm.bin) and pronunciation
// dictionary (cmudict-en-us.dict), over a whole clip.
//
// The vocabulary is the language model's `vocabulary` most probable words (unigram
// probability) that the dictionary spells, with every pronunciation the dictionary lists for
// them: loading and searching the full 72 000-word vocabulary costs about twice the time for no
// better lip sync (docs/recognition.md, "Audio only").
//
// A clip longer than max_utterance_seconds is decoded in pieces cut at the quietest 300 ms of
// the last third of each piece (a pause, in speech), each piece one utterance with its own
// cepstral mean: bounded memory and lattice size, and progress between pieces.
//
// Times: word start = boundary of its first frame, end = boundary after its last frame
// (frame_boundary_seconds), in the clip's media time.
//
// Load/configuration time only: the constructor reads the model, the language model and the
// dictionary (about 0.2-0.3 s); recognize() allocates. One thread at a time.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "coarticulation/vocabulary/audio_clip.h"
#include "coarticulation/vocabulary/media_time.h"
#include "coarticulation/vocabulary/progress.h"
#include "runtime/speech/pocketsphinx_decoder.h"

namespace jali::speech {

struct WordRecognizerConfig {
  PocketsphinxModel model;
  std::size_t vocabulary = 10000;     // most probable language-model words kept; 0 = all of them
  double language_weight = 6.5;       // -lw
  double beam = 1e-48;                // -beam: HMM pruning
  double word_beam = 7e-29;           // -wbeam: word-exit pruning
  double phone_beam = 1e-48;          // -pbeam: phone-transition pruning
  int max_hmms_per_frame = 30000;     // -maxhmmpf
  bool flat_pass = false;             // -fwdflat: second, flat-lexicon pass
  bool lattice_pass = true;           // -bestpath: lattice rescoring; gives word posteriors
  double max_utterance_seconds = 30;  // longer clips are decoded in pieces
};

struct RecognizedWord {
  std::string text;                 // the dictionary's spelling, lower case ("don't")
  std::vector<std::string> phones;  // the pronunciation recognized: CMUdict phones, no stress
  MediaTime start;
  MediaTime end;
  double posterior = 1.0;  // 0..1 from the lattice; 1 without lattice_pass
};

class WordRecognizer {
 public:
  // Throws RecognizerError naming a missing or unreadable model file.
  explicit WordRecognizer(const WordRecognizerConfig& config = {});
  ~WordRecognizer();
  WordRecognizer(const WordRecognizer&) = delete;
  WordRecognizer& operator=(const WordRecognizer&) = delete;

  // The words said in the clip, in time order; pauses, breaths and noises left out.
  // Progress: stage "recognizing words", after each piece.
  std::vector<RecognizedWord> recognize(const AudioClip& clip, const ProgressCallback& progress = {});

  std::size_t vocabulary_size() const noexcept;  // words (not pronunciations) loaded

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Where to cut `pcm` (decoder_pcm samples) into pieces of at most max_seconds: the centre of
// the quietest 300 ms in the last third of each piece. Returns the piece starts (first is 0).
std::vector<std::size_t> utterance_cuts(const std::vector<std::int16_t>& pcm, double max_seconds);

}  // namespace jali::speech
