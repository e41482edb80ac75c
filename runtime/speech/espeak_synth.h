#pragma once
// espeak-ng speech synthesis with exact phoneme timing: text in, the audio
// (mono float, espeak-ng's native 22050 Hz) and its AlignedSpeech out.
//
// Timing comes from espeak-ng itself: each phoneme starts at the sample of its
// espeakEVENT_PHONEME (the position in the synthesized audio, counted from the start of the
// utterance) and ends where the next one starts; the last ends with the audio. Lexical stress
// comes from espeak-ng's phoneme trace of the same synthesis (the phoneme list the events were
// made from, with its ' and , marks). Words come from espeakEVENT_WORD (text position of the word
// each following phoneme belongs to) mapped back to the words of the input, cut as
// text_to_phonemes cuts them. Where espeak-ng speaks several input words as one dictionary entry
// ("of the"), the entry's phonemes are shared out by each word's stand-alone phoneme count
// (the dev corpus uses the same heuristic, tests/data/corpus/README.md).
//
// Thread: any non-real-time thread; holds the EspeakSession lock for the whole synthesis
// (espeak-ng is global state), so concurrent calls are serialized. Allocates.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "coarticulation/vocabulary/aligned_speech.h"

namespace jali {

struct SynthOptions {
  std::string voice = "en-us";
  int rate_wpm = 175;   // espeakRATE, words per minute, 80..450
  int pitch = 50;       // espeakPITCH, 0..100
  int range = 50;       // espeakRANGE, 0..100
  int volume = 100;     // espeakVOLUME, 0..200 (100 = normal)
  int word_gap = 0;     // espeakWORDGAP, extra pause between words in units of 10 ms
  std::size_t max_text_bytes = 1u << 20;
  std::string source_name = "text";  // names the input in error messages
};

struct SynthesizedSpeech {
  int sample_rate = 0;         // Hz (22050 for espeak-ng's voices)
  std::vector<float> samples;  // mono, full scale ±1
  AlignedSpeech speech;        // notation "espeak"; duration = samples / rate
  // Every espeakEVENT_PHONEME as espeak-ng reported it (mnemonic without stress, first sample),
  // pauses included: the reference for tests and for anyone checking the timing.
  struct Event {
    std::string mnemonic;
    std::size_t sample = 0;
  };
  std::vector<Event> events;
  std::vector<std::string> unmapped;   // mnemonics with no phoneme of ours (their time -> silence)
  std::size_t zero_length = 0;         // phoneme events that got no samples (not in `speech`)
  std::size_t stress_unmatched = 0;    // events the trace could not be matched to (stress 0)
};

// Throws InputError (invalid UTF-8, text too long, option out of range) or EspeakError.
// Blank text -> no samples, no phonemes, duration 0.
SynthesizedSpeech synthesize(std::string_view text, const SynthOptions& options = {});

}  // namespace jali
