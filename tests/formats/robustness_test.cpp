// Damaged input never crashes the readers and never gets past them half-read: every cut and
// a fixed-seed set of byte corruptions of a corpus file either parse into a result that keeps
// the AlignedSpeech guarantees, or throw InputError (nothing else). Run under ASan/UBSan too.
#include <catch2/catch.hpp>
#include <random>
#include <string>

#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_events_jsonl.h"
#include "runtime/formats/text_decoding.h"
#include "runtime/formats/textgrid_reader.h"
#include "test_helpers.h"

using namespace jali;

namespace {

// The guarantees of aligned_speech.h, for whatever a damaged file still yields.
void check_guarantees(const AlignedSpeech& a) {
  REQUIRE(!a.phonemes.empty());
  for (std::size_t i = 0; i < a.phonemes.size(); ++i) {
    const PhonemeEvent& e = a.phonemes[i];
    REQUIRE(e.end > e.start);
    if (i > 0) REQUIRE(std::abs(e.start - a.phonemes[i - 1].end) <= 1e-4);
    if (e.word != PhonemeEvent::kNoWord) REQUIRE(e.word < a.words.size());
    if (is(e.phoneme, kPause)) REQUIRE(e.word == PhonemeEvent::kNoWord);
  }
  REQUIRE(std::abs(a.phonemes.back().end - a.duration) <= 1e-4);
}

enum class Outcome { Parsed, Refused };

template <typename Parse>
Outcome run(Parse&& parse, const std::string& text) {
  try {
    check_guarantees(parse(text));
    return Outcome::Parsed;
  } catch (const InputError&) {
    return Outcome::Refused;
  }
}

}  // namespace

TEST_CASE("a TextGrid cut at any byte is refused", "[sources][robustness]") {
  const std::string text = test::read_file(test::corpus("espeak_bilabial.TextGrid"));
  const std::size_t last = text.find_last_not_of(" \n");
  auto parse = [](const std::string& t) { return parse_textgrid(t, "cut"); };
  int refused = 0;
  for (std::size_t cut = 0; cut <= last; ++cut) {
    INFO("cut at byte " << cut);
    REQUIRE(run(parse, text.substr(0, cut)) == Outcome::Refused);
    ++refused;
  }
  CHECK(refused == static_cast<int>(last) + 1);
  CHECK(run(parse, text.substr(0, last + 1)) == Outcome::Parsed);
}

TEST_CASE("corrupted bytes in TextGrid, UTF-16 and JSON lines: a valid result or InputError",
          "[sources][robustness]") {
  const std::string tg = test::read_file(test::corpus("festival_slt_question.TextGrid"));
  const std::string utf16 = test::read_file(test::variant("espeak_bilabial.ipa.utf16le.TextGrid"));
  const std::string jl = test::read_file(test::variant("espeak_bilabial.jsonl"));
  std::mt19937 rng(20161);  // fixed seed: the same corruptions every run
  const char alphabet[] = "0123456789.-=\"<>!\n \tabcxyzAH\xC9\xFF\x00";
  int parsed = 0, refused = 0;
  for (int round = 0; round < 600; ++round) {
    for (int which = 0; which < 3; ++which) {
      std::string t = which == 0 ? tg : which == 1 ? utf16 : jl;
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < edits; ++k) {
        const std::size_t at = rng() % t.size();
        switch (rng() % 3) {
          case 0: t[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;  // replace
          case 1: t.erase(at, 1 + rng() % 8); break;                       // delete
          default: t.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
        }
        if (t.empty()) t = "x";
      }
      INFO("round " << round << " input " << which);
      Outcome o;
      if (which == 2) {
        o = run([](const std::string& s) { return parse_phoneme_events_jsonl(s, "c"); }, t);
      } else {
        o = run([](const std::string& s) { return parse_textgrid(decode_text(s, "c").utf8, "c"); },
                t);
      }
      (o == Outcome::Parsed ? parsed : refused)++;
    }
  }
  // Both outcomes occur: the corruptions reach the value checks, not only the tokenizer.
  CHECK(parsed > 0);
  CHECK(refused > 0);
}
