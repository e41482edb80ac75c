// Text to phonemes with espeak-ng (runtime/speech/espeak_g2p.h): words, stress, function words,
// and the text a G2P finds hard (numbers, abbreviations, non-ASCII, blank and very long lines).
#include <catch2/catch.hpp>

#include <string>
#include <thread>
#include <vector>

#include "coarticulation/vocabulary/input_error.h"
#include "runtime/speech/espeak_g2p.h"

using namespace jali;

namespace {
std::string spell(const PlannedWord& w) {
  std::string s;
  for (const auto& p : w.phonemes) {
    if (!s.empty()) s += ' ';
    s += apple_symbol(p.phoneme);
    if (p.stress != Stress::None) s += std::to_string(static_cast<int>(p.stress));
  }
  return s;
}
int count_stress(const PlannedWord& w, Stress s) {
  int n = 0;
  for (const auto& p : w.phonemes) n += p.stress == s;
  return n;
}
bool contains(const PlannedWord& w, Phoneme ph) {
  for (const auto& p : w.phonemes)
    if (p.phoneme == ph) return true;
  return false;
}
}  // namespace

TEST_CASE("g2p: dictionary words get espeak-ng's phonemes with lexical stress") {
  const auto words = text_to_phonemes("Hello world, my name is Bob.");
  REQUIRE(words.size() == 6);
  CHECK(words[0].text == "Hello");
  CHECK(spell(words[0]) == "h AX l OW1");  // espeak-ng en-us: h@l'oU
  CHECK(spell(words[1]) == "w ER1 l d");    // w'3:ld
  CHECK(spell(words[3]) == "n EY1 m");
  CHECK(spell(words[5]) == "b AA1 b");
  CHECK(words[0].espeak == "h_@_l_'oU");
  // Offsets point at the word in the input.
  const std::string text = "Hello world, my name is Bob.";
  for (const auto& w : words) CHECK(text.substr(w.offset, w.text.size()) == w.text);
  // Clause punctuation is a pause after the word.
  CHECK(words[1].pause_after);
  CHECK_FALSE(words[0].pause_after);
  CHECK(words[5].pause_after);
  for (const auto& w : words) CHECK(w.unmapped.empty());
}

TEST_CASE("g2p: function words are flagged de-stressed, content words are not") {
  const auto words = text_to_phonemes("The cat sat on the mat of a friend");
  REQUIRE(words.size() == 9);
  CHECK(words[0].destressed);       // the
  CHECK_FALSE(words[1].destressed); // cat
  CHECK_FALSE(words[2].destressed); // sat
  CHECK(words[3].destressed);       // on
  CHECK(words[6].destressed);       // of
  CHECK(words[7].destressed);       // a
  CHECK_FALSE(words[8].destressed); // friend
  CHECK(count_stress(words[1], Stress::Primary) == 1);
}

TEST_CASE("g2p: a word can be split across espeak-ng's multi-word entries without losing phonemes") {
  // espeak-ng speaks "of the" as one dictionary entry; here each keeps its own phonemes.
  const auto words = text_to_phonemes("of the");
  REQUIRE(words.size() == 2);
  CHECK(contains(words[0], Phoneme::v));
  CHECK(contains(words[1], Phoneme::D));
  CHECK_FALSE(contains(words[0], Phoneme::D));
}

TEST_CASE("g2p: unknown words get letter-to-sound rules, one primary stress") {
  for (const char* word : {"blorptastic", "Zyxqwert", "snarfelwump"}) {
    INFO(word);
    const auto words = text_to_phonemes(word);
    REQUIRE(words.size() == 1);
    CHECK(words[0].phonemes.size() >= 5);
    CHECK(count_stress(words[0], Stress::Primary) >= 1);
    CHECK(words[0].unmapped.empty());
  }
}

TEST_CASE("g2p: numbers and abbreviations are read out and stay one word each") {
  const auto words = text_to_phonemes("42 Dr. 3:45pm 100% $5 etc.");
  REQUIRE(words.size() == 6);
  // 42 = "forty two": f ... t UW
  CHECK(words[0].phonemes.front().phoneme == Phoneme::f);
  CHECK(words[0].phonemes.back().phoneme == Phoneme::UW);
  CHECK(count_stress(words[0], Stress::Primary) == 2);
  // Dr. = "doctor"
  CHECK(spell(words[1]).rfind("d AA1 k t", 0) == 0);
  // 3:45pm = "three forty five p m"
  CHECK(words[2].phonemes.front().phoneme == Phoneme::T);
  CHECK(words[2].phonemes.back().phoneme == Phoneme::m);
  // 100% ends in "percent", $5 holds "five" (f AY v) and "dollars"
  CHECK(words[3].phonemes.back().phoneme == Phoneme::t);
  CHECK(contains(words[4], Phoneme::AY));
  CHECK(contains(words[4], Phoneme::l));
  for (const auto& w : words) CHECK(w.unmapped.empty());
}

TEST_CASE("g2p: non-ASCII text: accents, other scripts, symbols") {
  const auto words = text_to_phonemes("café naïve Zürich привет 你好 😀 — “quoted”");
  // The dash is punctuation, not a word: 7 words remain and the dash is a pause after 😀.
  REQUIRE(words.size() == 7);
  CHECK(spell(words[0]) == "k AE f EY1");
  CHECK(words[1].phonemes.size() == 4);
  for (const auto& w : words) {
    INFO(w.text << " [" << w.espeak << "]");
    CHECK_FALSE(w.phonemes.empty());
    CHECK(w.unmapped.empty());  // long vowels of other voices ("E:") map to their short vowel
  }
  CHECK(words[5].pause_after);
  CHECK(words[6].text == "“quoted”");
}

TEST_CASE("g2p: empty, blank and control-character text gives no words") {
  CHECK(text_to_phonemes("").empty());
  CHECK(text_to_phonemes("   \t\r\n  ").empty());
  CHECK(text_to_phonemes(std::string("\0\x01\x1b", 3)).empty());
  CHECK(text_to_phonemes("... -- , ( )").empty());
  // A symbol on its own is read out, as espeak-ng speaks it ("!?" -> "exclamation").
  CHECK_FALSE(text_to_phonemes("!?").empty());
  // A NUL inside text separates words instead of cutting the text short.
  const auto words = text_to_phonemes(std::string("one\0two", 7));
  REQUIRE(words.size() == 2);
  CHECK(words[1].text == "two");
}

TEST_CASE("g2p: invalid UTF-8 is a clear error naming the byte") {
  try {
    text_to_phonemes("good \xC3\x28 bad");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "text: byte 5: invalid UTF-8 sequence (expected UTF-8 text)");
  }
  CHECK(find_invalid_utf8("\xED\xA0\x80") == 0);      // surrogate
  CHECK(find_invalid_utf8("ab\xC0\xAF") == 2);        // overlong '/'
  CHECK(find_invalid_utf8("ok \xF0\x9F\x98") == 3);   // truncated
  CHECK(find_invalid_utf8("caf\xC3\xA9") == std::string_view::npos);
}

TEST_CASE("g2p: a 10 000-character line is handled in full") {
  std::string line;
  const std::string sentence = "Peter Piper picked a peck of pickled peppers, ";  // 8 words
  int n = 0;
  while (line.size() + sentence.size() <= 10000) {
    line += sentence;
    ++n;
  }
  while (line.size() < 10000) line += 'a';  // an odd last word: "aaaa..." (letter rules)
  REQUIRE(line.size() == 10000);
  const auto words = text_to_phonemes(line);
  REQUIRE(words.size() == static_cast<std::size_t>(8 * n + 1));
  for (const auto& w : words) REQUIRE_FALSE(w.phonemes.empty());
  CHECK(spell(words[0]) == spell(words[8]));  // the same word, the same phonemes every time
  CHECK(words[8 * n - 1].pause_after);

  G2POptions small;
  small.max_text_bytes = 100;
  small.source_name = "<stdin>:3";
  CHECK_THROWS_WITH(text_to_phonemes(line, small),
                    "<stdin>:3: text of 10000 bytes is longer than the 100-byte limit");
}

TEST_CASE("g2p: unknown voice is a clear error") {
  G2POptions o;
  o.voice = "no-such-voice";
  CHECK_THROWS_WITH(text_to_phonemes("hello", o), Catch::Contains("unknown voice 'no-such-voice'"));
  // The session is released: the next call works.
  CHECK(text_to_phonemes("hello").size() == 1);
}

TEST_CASE("g2p: calls from several threads are serialized and give the same result") {
  const std::string text = "The quick brown fox jumps over the lazy dog, twice.";
  const auto expected = text_to_phonemes(text);
  std::vector<std::vector<PlannedWord>> results(4);
  std::vector<std::thread> threads;
  for (auto& r : results)
    threads.emplace_back([&r, &text] {
      for (int k = 0; k < 20; ++k) r = text_to_phonemes(text);
    });
  for (auto& t : threads) t.join();
  for (const auto& r : results) {
    REQUIRE(r.size() == expected.size());
    for (std::size_t i = 0; i < r.size(); ++i) CHECK(spell(r[i]) == spell(expected[i]));
  }
}

TEST_CASE("g2p: espeak-ng phoneme strings: pauses, linking and language marks carry no phoneme") {
  PlannedWord w;
  append_espeak_phonemes("(fr)b|'oU|;|_:|(en)m|zz9", "|", w);
  CHECK(spell(w) == "b OW1 m");
  REQUIRE(w.unmapped.size() == 1);
  CHECK(w.unmapped[0] == "zz9");
  CHECK(w.espeak == "b_'oU_m_zz9");
}
