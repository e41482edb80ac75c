#pragma once
// What a phoneme file (Praat TextGrid, JSON lines of phoneme events) gives the engine: the
// aligned phonemes of one stream with their words. Produced at load time; read-only after.
//
// Guarantees (docs/phoneme-events.md, "What a reader delivers"):
//  - `phonemes` are in time order and contiguous: each starts where the previous one ends
//    (gaps in the file are filled with Silence; consecutive pauses are merged into one;
//    gaps or overlaps under kBoundaryTolerance = 0.1 ms are kept as written);
//    the first starts at the file's start (TextGrid xmin; 0 for JSON lines), the last ends at
//    `duration`.
//  - every event's times are the file's own times (except the inner boundary of a label that
//    spells two phonemes, see split_fraction()).
//  - `word` is an index into `words`, or PhonemeEvent::kNoWord for pauses; word_first and
//    word_last mark the first and last non-pause phoneme of each word; destressed_word equals
//    words[word].destressed.
#include <string>
#include <string_view>
#include <vector>

#include "coarticulation/vocabulary/media_time.h"
#include "coarticulation/vocabulary/phoneme.h"

namespace jali {

struct WordInterval {
  std::string text;         // as written in the file (UTF-8)
  MediaTime start;          // seconds, media time
  MediaTime end;
  bool destressed = false;  // is_function_word(word_key(text)): a de-stressed function word
};

struct AlignedSpeech {
  std::vector<PhonemeEvent> phonemes;
  std::vector<WordInterval> words;
  MediaTime duration;    // end of the covered time: TextGrid xmax, or the last event's end
  std::string notation;  // how the labels were written: "arpabet" | "ipa" | "jsonl"
};

// The form of a word looked up in the function-word list: ASCII-lowercased, with leading and
// trailing ASCII punctuation other than the apostrophe taken off ("The," -> "the", "don't" stays).
std::string word_key(std::string_view word);

// A pause label in every notation: "" (what MFA writes for silence), "sil", "sp" (short pause)
// and "spn" (spoken noise: MFA's label for an unknown word), any case, surrounding blanks ignored.
bool is_pause_label(std::string_view label);

}  // namespace jali
