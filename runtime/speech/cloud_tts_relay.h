#pragma once
// Relays from cloud TTS: the viseme timing a cloud voice returns beside its
// audio becomes phoneme class events (an AlignedSpeech, notation "azure-viseme" or
// "polly-viseme"), so a character voiced by Azure or Polly gets JALI curves too.
//
//   Azure Speech: VisemeReceived events, recorded as JSON lines, one event per line:
//       {"AudioOffset": 1250000, "VisemeId": 21}
//     AudioOffset in ticks of 100 ns from the start of the audio; VisemeId 0..21. The camelCase
//     spelling of the JavaScript SDK ("audioOffset", "visemeId") is read too.
//   Amazon Polly: speech marks exactly as SynthesizeSpeech returns them (JSON lines):
//       {"time":125,"type":"viseme","value":"p"}   {"time":0,"type":"word","start":0,"end":4,"value":"Mary"}
//     time in ms; "sentence" and "ssml" marks are read and ignored.
//
// Each viseme event becomes the representative phoneme of its class
// (cloud_tts_viseme_tables.h), lasting until the next event; the last lasts until
// `duration` (the audio's length; without it, kLastEventSeconds). Events at the same time as
// the next one carry no time of their own and are dropped (counted). Polly word marks give words
// (function words de-stressed); visemes carry no lexical stress, so the longest vowel of each
// content word is taken as its stressed one (stressed vowels are the longer ones), and Azure
// vowels, having no words, are unstressed.
//
// Load time only (allocates; throws InputError "file:line: what was expected").
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "coarticulation/vocabulary/aligned_speech.h"

namespace jali {

enum class CloudTtsFormat { Azure, Polly };

struct CloudRelayOptions {
  std::optional<double> duration;  // seconds of audio; must not end before the last event
};

struct CloudRelayResult {
  AlignedSpeech speech;
  std::size_t events = 0;         // viseme events read
  std::size_t same_time = 0;      // dropped: at the same time as the next event
};

inline constexpr double kLastEventSeconds = 0.1;

CloudRelayResult relay_cloud_visemes(std::string_view text, CloudTtsFormat format,
                                     const std::string& origin, const CloudRelayOptions& options = {});
// Reads the file (UTF-8) and relays it. Throws InputError naming the file.
CloudRelayResult read_cloud_visemes(const std::string& path, CloudTtsFormat format,
                                    const CloudRelayOptions& options = {});

// "azure" or "polly" (case-insensitive); std::nullopt otherwise.
std::optional<CloudTtsFormat> parse_cloud_tts_format(std::string_view name);

}  // namespace jali
