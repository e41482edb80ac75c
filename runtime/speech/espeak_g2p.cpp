#include "runtime/speech/espeak_g2p.h"

#include <espeak-ng/speak_lib.h>

#include <cstdint>

#include "coarticulation/function_words.h"
#include "coarticulation/vocabulary/input_error.h"
#include "coarticulation/vocabulary/aligned_speech.h"
#include "runtime/speech/espeak_session.h"

namespace jali {

namespace {

// U+200C ZERO WIDTH NON-JOINER between phonemes: espeak-ng's own mnemonics contain '_' (pauses
// "_:") and most ASCII punctuation, never U+200C (the corpus tool uses the same separator).
constexpr char32_t kSeparator = 0x200C;
constexpr std::string_view kSeparatorUtf8 = "\xE2\x80\x8C";

// Length of the UTF-8 sequence at text[i] (its code point in *cp), 0 if invalid.
std::size_t utf8_length(std::string_view text, std::size_t i, char32_t* cp) noexcept {
  *cp = 0xFFFD;  // what an invalid sequence reads as
  const auto b0 = static_cast<unsigned char>(text[i]);
  if (b0 < 0x80) {
    *cp = b0;
    return 1;
  }
  std::size_t n;
  char32_t c;
  char32_t min;
  if ((b0 & 0xE0) == 0xC0) { n = 2; c = b0 & 0x1F; min = 0x80; }
  else if ((b0 & 0xF0) == 0xE0) { n = 3; c = b0 & 0x0F; min = 0x800; }
  else if ((b0 & 0xF8) == 0xF0) { n = 4; c = b0 & 0x07; min = 0x10000; }
  else return 0;
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(text[i + k]);
    if ((b & 0xC0) != 0x80) return 0;
    c = (c << 6) | (b & 0x3F);
  }
  if (c < min || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return 0;
  *cp = c;
  return n;
}

// White space for word splitting: ASCII blanks, all C0 controls and DEL (so a stray NUL or
// escape code cannot reach espeak-ng, which stops at NUL), NBSP, the Unicode spaces
// U+2000..U+200A, line/paragraph separators, U+202F, U+205F, U+3000.
bool is_space(char32_t c) noexcept {
  return c <= 0x20 || c == 0x7F || c == 0xA0 || (c >= 0x2000 && c <= 0x200A) || c == 0x2028 ||
         c == 0x2029 || c == 0x202F || c == 0x205F || c == 0x3000;
}

// Clause-ending punctuation at the end of a word (espeak-ng pauses there as well).
bool ends_clause(std::string_view word) noexcept {
  static constexpr std::string_view kUtf8Ends[] = {"\xE2\x80\xA6" /* … */, "\xE2\x80\x94" /* — */,
                                                   "\xE2\x80\x93" /* – */};
  // Closing quotes and brackets after the punctuation ("end.)" "said,\"") do not hide it.
  while (!word.empty() && (word.back() == '"' || word.back() == '\'' || word.back() == ')' ||
                           word.back() == ']'))
    word.remove_suffix(1);
  if (word.empty()) return false;
  const char c = word.back();
  if (c == ',' || c == '.' || c == ';' || c == ':' || c == '!' || c == '?') return true;
  for (auto e : kUtf8Ends)
    if (word.ends_with(e)) return true;
  return false;
}

// A letter, digit or symbol espeak-ng could read out: ASCII alphanumerics and every non-ASCII
// code point outside the punctuation blocks (General Punctuation U+2000..U+206F, CJK
// punctuation U+3000..U+303F, Latin-1 punctuation U+00A1..U+00BF).
bool has_alnum(std::string_view word) noexcept {
  char32_t c;
  for (std::size_t i = 0; i < word.size();) {
    const std::size_t n = utf8_length(word, i, &c);
    if (n == 0) return true;  // cannot happen: the text was validated
    i += n;
    if ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) return true;
    if (c >= 0x80 && !(c >= 0xA1 && c <= 0xBF) && !(c >= 0x2000 && c <= 0x206F) &&
        !(c >= 0x3000 && c <= 0x303F))
      return true;
  }
  return false;
}

}  // namespace

std::size_t find_invalid_utf8(std::string_view text) noexcept {
  char32_t cp;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_length(text, i, &cp);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

void check_espeak_text(std::string_view text, std::size_t max_bytes, const std::string& source_name) {
  if (text.size() > max_bytes)
    throw InputError::at(source_name, 0,
                         "text of " + std::to_string(text.size()) + " bytes is longer than the " +
                             std::to_string(max_bytes) + "-byte limit");
  if (const auto bad = find_invalid_utf8(text); bad != std::string_view::npos)
    throw InputError::at(source_name, 0,
                         "byte " + std::to_string(bad) + ": invalid UTF-8 sequence (expected UTF-8 text)");
}

void append_espeak_phonemes(std::string_view phoneme_string, std::string_view separator,
                            PlannedWord& word) {
  auto add_mnemonic = [&](std::string_view m) {
    // Language switch marks "(en)", "(fr)", glued to the next phoneme: espeak-ng changed voice
    // mid-text; the phonemes that follow are the other language's, mapped (or reported) one by one.
    while (!m.empty() && m.front() == '(') {
      const auto close = m.find(')');
      if (close == std::string_view::npos) break;
      m.remove_prefix(close + 1);
    }
    if (m.empty()) return;
    // ';' is espeak-ng's linking mark (a palatal glide it folds into the next vowel, not a
    // phoneme of its own; tests/data/corpus/README.md "hook(;)"). '_' starts a pause.
    if (m == ";" || m.front() == '_') return;
    if (!word.espeak.empty()) word.espeak += '_';
    word.espeak += m;
    auto spelling = from_espeak(m);
    // Voices of other languages (espeak-ng switches for other scripts) write long vowels with
    // espeak's length mark ("E:", "I:"), absent from the en-us table; length changes no viseme
    // (data/ipa.tsv drops IPA ː for the same reason), so the short vowel stands in.
    if (!spelling && m.size() > 1 && m.back() == ':') spelling = from_espeak(m.substr(0, m.size() - 1));
    if (!spelling) {
      word.unmapped.emplace_back(m);
      return;
    }
    for (int k = 0; k < spelling->count; ++k) word.phonemes.push_back(spelling->items[k]);
  };
  auto add_group = [&](std::string_view group) {
    while (!group.empty()) {
      const auto cut = group.find(separator);
      add_mnemonic(group.substr(0, cut));
      if (cut == std::string_view::npos) break;
      group.remove_prefix(cut + separator.size());
    }
  };
  while (!phoneme_string.empty()) {
    const auto space = phoneme_string.find_first_of(" \n");
    add_group(phoneme_string.substr(0, space));
    if (space == std::string_view::npos) break;
    phoneme_string.remove_prefix(space + 1);
  }
}

std::vector<TextSpan> split_words(std::string_view text) {
  std::vector<TextSpan> spans;
  char32_t cp;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t n = utf8_length(text, i, &cp);
    if (n == 0) n = 1;  // not valid UTF-8: callers validate first; never loop forever
    if (is_space(cp)) {
      i += n;
      continue;
    }
    const std::size_t begin = i;
    while (i < text.size()) {
      n = utf8_length(text, i, &cp);
      if (n == 0) n = 1;
      if (is_space(cp)) break;
      i += n;
    }
    spans.push_back({begin, i - begin});
  }
  return spans;
}

PlannedWord translate_word(EspeakSession&, std::string_view word, std::size_t offset) {
  PlannedWord w;
  w.text = std::string(word);
  w.offset = offset;
  const std::string z = w.text;  // NUL-terminated copy for espeak-ng
  const void* p = z.c_str();
  const int mode = static_cast<int>(kSeparator) << 8;  // ASCII mnemonics, U+200C between phonemes
  // espeak_TextToPhonemes returns one clause per call (a word like "a,b" holds two).
  while (p != nullptr) {
    const char* ph = espeak_TextToPhonemes(&p, espeakCHARS_UTF8, mode);
    if (ph != nullptr) append_espeak_phonemes(ph, kSeparatorUtf8, w);
  }
  w.destressed = is_function_word(word_key(w.text));
  w.pause_after = ends_clause(w.text);
  return w;
}

std::vector<PlannedWord> text_to_phonemes(std::string_view text, const G2POptions& options) {
  check_espeak_text(text, options.max_text_bytes, options.source_name);

  std::vector<TextSpan> spans = split_words(text);
  std::vector<PlannedWord> out;
  if (spans.empty()) return out;  // no espeak-ng needed for blank text

  EspeakSession session;
  session.set_voice(options.voice);
  out.reserve(spans.size());
  for (const TextSpan& span : spans) {
    PlannedWord w = translate_word(session, text.substr(span.offset, span.length), span.offset);
    if (w.phonemes.empty() && w.unmapped.empty() && !has_alnum(w.text)) {
      // Pure punctuation ("—", "..."): not a word; its pause goes to the word before.
      if (w.pause_after && !out.empty()) out.back().pause_after = true;
      continue;
    }
    out.push_back(std::move(w));
  }
  return out;
}

}  // namespace jali
