#pragma once
// One entry point for `--phonemes FILE`: a Praat TextGrid or JSON lines of phoneme events,
// told apart by content, then by extension. Load time only; throws InputError.
//   content: "File type = ..." (or Praat's binary "ooBinaryFile") -> TextGrid;
//            first non-blank character '{' or '#'                 -> JSON lines;
//   otherwise the extension: .TextGrid (any case) -> TextGrid; .jsonl, .ndjson, .json -> JSON lines.
#include <string>

#include "coarticulation/vocabulary/aligned_speech.h"

namespace jali {

AlignedSpeech read_phoneme_file(const std::string& path);

}  // namespace jali
