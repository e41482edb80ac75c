#pragma once
// A corpus utterance as the product reads it (jali_formats): its audio and its TextGrid
// alignment. For suites that link jali_formats; corpus_readers.h reads WAVs without it.
#include <string>

#include "coarticulation/vocabulary/aligned_speech.h"
#include "runtime/formats/audio_file.h"
#include "runtime/formats/phoneme_file.h"
#include "support/test_data.h"

namespace jali::test {

struct Utterance {
  std::string name;  // e.g. "espeak_bilabial"
  AudioClip clip;
  AlignedSpeech speech;
};

// The audio of corpus utterance `name` (corpus/<name>.wav).
inline AudioClip corpus_clip(const std::string& name) { return read_audio_file(corpus(name + ".wav")); }

// The audio and the alignment (corpus/<name>.TextGrid) of corpus utterance `name`.
inline Utterance load_utterance(const std::string& name) {
  return {name, corpus_clip(name), read_phoneme_file(corpus(name + ".TextGrid"))};
}

}  // namespace jali::test
