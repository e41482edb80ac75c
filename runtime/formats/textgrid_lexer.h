#pragma once
// Tokenizer for Praat's text formats (long "ooTextFile" and short), load time only.
//
// Praat's text format is a flat sequence of numbers, "strings" (a doubled "" is one quote;
// a string may span lines) and <flags>; everything else — `xmin =`, `item [1]:`, and `!`
// comments to the end of a line — is commentary for human readers (Praat manual, "TextGrid
// file formats"). The lexer keeps that commentary as Word tokens so that the reader can check
// the long format's labels and quote them in error messages.
#include <string>
#include <string_view>
#include <vector>

namespace jali {

enum class TextGridTokenKind {
  Number,     // a real number; `nan`, `inf` and Praat's `--undefined--` are Numbers too (non-finite)
  BadNumber,  // starts like a number but is not one ("0.5x", "1/3"): an error wherever a value is read
  String,     // value = the string's content, quotes removed and "" un-doubled
  Flag,       // <exists>, <absent>: value = the text between < and >
  Word,       // commentary: labels such as `xmin`, `=`, `item`, `[1]:`
  End,        // end of text
};

struct TextGridToken {
  TextGridTokenKind kind = TextGridTokenKind::End;
  std::string_view raw;  // the token as written (a view into the lexed text)
  std::string value;     // String / Flag content
  double number = 0.0;   // Number value
  long line = 0;         // 1-based line where the token starts
};

// Splits `text` (UTF-8) into tokens, ending with one End token. Throws InputError
// ("origin:line: ...") for a string that is never closed. The tokens view into `text`.
std::vector<TextGridToken> lex_textgrid(std::string_view text, const std::string& origin);

}  // namespace jali
