#pragma once
// Text to phonemes with espeak-ng: plain UTF-8 text in, words with their
// phonemes (our inventory, Apple notation + ER) and lexical stress out, no times.
//
// How: the text is cut into words at white space; each word goes through espeak-ng's
// translator on its own (espeak_TextToPhonemes), so every phoneme belongs to exactly one input
// word even where espeak-ng would merge words ("of the") or expand one into several ("42" ->
// "forty two", "Dr." -> "doctor", "$5" -> "five dollars"). Words missing from espeak-ng's
// dictionary get its letter-to-sound rules; nothing is dropped silently: an espeak-ng mnemonic
// we cannot map is kept in PlannedWord::unmapped, a word espeak-ng speaks no sound for keeps an
// empty phoneme list. Stress is espeak-ng's for the word said on its own ('→1, ,→2, else 0);
// function words (coarticulation/function_words.h) are flagged `destressed` (paper §4.2,
// convention 2) whatever their lexical stress.
//
// Thread safety: espeak-ng is a global-state library. text_to_phonemes holds the process-wide
// EspeakSession lock while it translates, so calls from several threads are serialized (a long
// text blocks other espeak-ng users, e.g. `jali say`, until it is done). Not for real-time
// threads: it allocates and blocks.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "coarticulation/notation.h"

namespace jali {

class EspeakSession;

struct G2POptions {
  std::string voice = "en-us";              // espeak-ng voice; phoneme table data/espeak.tsv is en-us
  std::size_t max_text_bytes = 1u << 20;    // longer text -> InputError (bounded work per call)
  std::string source_name = "text";         // names the input in error messages
};

struct PlannedWord {
  std::string text;                         // the word as written (UTF-8, punctuation kept)
  std::size_t offset = 0;                   // byte offset of `text` in the input
  std::vector<StressedPhoneme> phonemes;    // in speaking order; empty if espeak-ng said nothing
  bool destressed = false;                  // is_function_word(word_key(text))
  bool pause_after = false;                 // clause punctuation (, . ; : ! ? …) ends the word
  std::string espeak;                       // espeak-ng's own spelling, phonemes joined by '_'
  std::vector<std::string> unmapped;        // espeak-ng mnemonics with no phoneme of ours
};

// Throws InputError for invalid UTF-8 ("text: byte 17: invalid UTF-8 sequence") or text longer
// than max_text_bytes; EspeakError if espeak-ng cannot start or the voice is unknown.
// Empty or blank text -> no words. C0 control characters count as white space.
std::vector<PlannedWord> text_to_phonemes(std::string_view text, const G2POptions& options = {});

// Splits one espeak-ng phoneme string (phonemes separated by `separator`, words by ' ') into
// phonemes of ours appended to `word` (phonemes, unmapped, espeak). Pauses ('_', '_:'),
// language-switch marks ("(fr)") and espeak-ng's linking mark ';' carry no phoneme and are
// skipped. Exposed for tests and for the synthesizer, which reads the same strings.
void append_espeak_phonemes(std::string_view phoneme_string, std::string_view separator,
                            PlannedWord& word);

// The words of `text` as text_to_phonemes cuts them: byte offset and length of each run of
// non-white-space. `text` must be valid UTF-8 (find_invalid_utf8).
struct TextSpan {
  std::size_t offset = 0;
  std::size_t length = 0;
};
std::vector<TextSpan> split_words(std::string_view text);

// One word through espeak-ng's translator with the voice the session has selected: fills
// phonemes, unmapped, espeak, destressed and pause_after of a PlannedWord for `word`. Holding
// the session proves the espeak-ng lock is held (the synthesizer calls this while it holds it).
PlannedWord translate_word(EspeakSession& session, std::string_view word, std::size_t offset);

// Checks UTF-8 (no overlongs, surrogates or code points above U+10FFFF). Returns the byte
// offset of the first invalid sequence, or std::string_view::npos when valid.
std::size_t find_invalid_utf8(std::string_view text) noexcept;

// The checks every espeak-ng input passes first: at most max_bytes, valid UTF-8. Throws
// InputError at `source_name`, offset 0, naming the limit or the first invalid byte.
void check_espeak_text(std::string_view text, std::size_t max_bytes, const std::string& source_name);

}  // namespace jali
