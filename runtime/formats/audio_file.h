#pragma once
// Reading speech audio files (WAV, FLAC, AIFF, ... whatever libsndfile reads).
// Multi-channel files are down-mixed to mono by averaging the channels (reported in
// AudioClip::source_channels so the CLI can say so). Samples are float in [-1, 1] as
// libsndfile scales them; NaN/Inf are left as they are: the analysis counts and handles them.
#include <string>

#include "coarticulation/vocabulary/audio_clip.h"

namespace jali {

// Throws InputError naming the file if it is missing, unreadable or not audio, or if its
// sample rate is outside what the runtime supports (8 kHz .. 192 kHz).
AudioClip read_audio_file(const std::string& path);

}  // namespace jali
