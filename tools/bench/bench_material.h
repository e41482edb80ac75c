#pragma once
// The speech the bench plays: one bundled utterance (audio + aligned phonemes), brought to the
// requested sample rate and tiled end to end until it lasts the requested number of seconds.
// Configuration time only (allocates, reads files, throws jali::InputError).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "coarticulation/vocabulary/audio_clip.h"
#include "coarticulation/vocabulary/aligned_speech.h"

namespace jali::bench {

struct BenchMaterial {
  AudioClip clip;        // mono at the requested rate, `seconds` long (at least one whole utterance)
  AlignedSpeech speech;  // the utterance's phonemes repeated with the audio
  std::string source;    // "human_alsa_front_left.wav (48000 Hz) x3"
  std::size_t utterance_samples = 0;  // the tiling period (the utterance padded to its phonemes)
};

// Many streams as independent voices: stream i plays the material from i / N of an utterance
// in to its end, so the streams say different things at any instant and end one after another
// over one utterance. Played in step instead, every stream reaches a phoneme boundary and its end
// of input (which flushes the look-ahead) in the same millisecond: a load burst that independent
// talkers do not make. Stream 0 is the material itself.
struct PhasedMaterial {
  std::vector<std::size_t> offsets;                // per stream, into the material's samples
  std::vector<std::vector<PhonemeEvent>> phonemes; // per stream, in its own media time

  std::span<const float> stream_samples(const BenchMaterial& m, std::size_t i) const {
    return std::span<const float>(m.clip.samples).subspan(offsets[i]);
  }
};
// A phoneme the start cuts into is left out (that stream's audio begins inside it).
// `in_step`: every offset 0 (every stream plays the material from the start).
PhasedMaterial phase_streams(const BenchMaterial& m, int streams, bool in_step = false);

// Reads `audio_path` + `phoneme_path`, resamples to `rate` when they differ (resample_clip), and tiles the pair
// (each copy's phonemes shifted by the copy's start; silence pads the audio to the phonemes'
// end) until it covers `seconds`.
BenchMaterial load_material(const std::string& audio_path, const std::string& phoneme_path, int rate,
                            double seconds);

// The bundled corpus folder: $JALI_CORPUS, else tests/data/corpus found upwards from the
// executable or the current directory. Throws InputError if none exists.
std::string corpus_dir();

}  // namespace jali::bench
