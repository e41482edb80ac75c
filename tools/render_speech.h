#pragma once
// Where `jali render` gets its aligned phonemes: a phoneme file (--phonemes), a transcript
// aligned to the audio (--transcript / --text), or, with neither, the words recognized in the
// audio itself. Then the checks that phonemes and audio belong together, each failed one a
// warning line on stderr (docs/render.md, "Warnings").
#include <string>

#include "coarticulation/vocabulary/aligned_speech.h"
#include "coarticulation/vocabulary/audio_clip.h"
#include "tools/progress_line.h"

namespace jali::cli {

struct RenderSpeechSource {
  std::string phoneme_path;     // --phonemes
  std::string transcript_path;  // --transcript
  std::string text;             // --text
  std::string speech_model;     // --speech-model: pocketsphinx model directory ("" = Debian's)
  std::string recognizer;       // --recognizer: settings of the audio-only path (speech_from_audio.h)
};

// Throws what the readers, the aligner and the recognizer throw (InputError, RecognizerError).
AlignedSpeech render_speech(const AudioClip& clip, const RenderSpeechSource& source, ProgressLine& progress);

}  // namespace jali::cli
