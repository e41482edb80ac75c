#pragma once
// JSON lines of phoneme events (schema: docs/phoneme-events.md), one object per line:
//   {"phoneme":"AH1","start":2.54,"end":2.83,"word":"what","word_index":0}
// Blank lines and lines starting with '#' are skipped.
//
// Two entry points:
//  - parse_phoneme_event_line(): one line, no exceptions, for live ingest (stdin, sockets).
//    Allocates (strings); call it on the ingest thread, never on a real-time thread.
//  - read_phoneme_events_jsonl*(): a whole file into AlignedSpeech (load time; throws InputError
//    "file:line: ..."), which also checks order and word consistency across lines.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/vocabulary/aligned_speech.h"

namespace jali {

// What one line says. A label may spell two phonemes ("notation":"espeak", "A@" -> AA r):
// then `count` is 2 and the line's interval is shared by split_fraction() (phoneme_timeline.h).
struct PhonemeEventLine {
  bool is_event = false;             // false: blank line or '#' comment, nothing else is set
  std::array<PhonemeEvent, 2> events{};
  int count = 0;
  // Word as the line gives it. For pauses these are ignored (pauses belong to no word).
  std::optional<std::uint64_t> word_index;   // "word_index": the producer's word number
  std::string word;                          // "word": its text ("" if not given)
  std::optional<bool> destressed;            // "destressed", if given
  std::optional<bool> word_first, word_last; // "word_first" / "word_last", if given
  // events[i].word is left kNoWord and the word flags false: the caller numbers words
  // (the file reader: index into AlignedSpeech::words); events[i].destressed_word is set from
  // `destressed` or, if absent, from is_function_word(word_key(word)).
};

// Parses one line (without its line break; a trailing '\r' is allowed). Returns "" on success,
// otherwise what was expected and what was found, without file or line (the caller adds them).
std::string parse_phoneme_event_line(std::string_view line, PhonemeEventLine& out);

// A whole file: decoded like every text input (text_decoding.h); messages start with `path`.
AlignedSpeech read_phoneme_events_jsonl_file(const std::string& path);
// Text already in UTF-8; `origin` names it in messages.
AlignedSpeech parse_phoneme_events_jsonl(std::string_view utf8_text, const std::string& origin);

}  // namespace jali
