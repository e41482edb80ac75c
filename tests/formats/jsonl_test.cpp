// JSON lines of phoneme events: the file reader gives the same AlignedSpeech as the TextGrid
// of the same alignment; the single-line parser (live ingest) reports errors as strings.
#include <catch2/catch.hpp>
#include <string>

#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_events_jsonl.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/formats/textgrid_reader.h"
#include "test_helpers.h"

using namespace jali;

TEST_CASE("JSON lines of a corpus alignment equal its TextGrid", "[sources][jsonl]") {
  const AlignedSpeech tg = read_textgrid_file(test::corpus("espeak_bilabial.TextGrid"));
  const AlignedSpeech jl = read_phoneme_file(test::variant("espeak_bilabial.jsonl"));
  CHECK(jl.notation == "jsonl");
  REQUIRE(jl.phonemes.size() == tg.phonemes.size());
  for (std::size_t i = 0; i < tg.phonemes.size(); ++i) {
    INFO("event " << i);
    CHECK(jl.phonemes[i].phoneme == tg.phonemes[i].phoneme);
    CHECK(jl.phonemes[i].stress == tg.phonemes[i].stress);
    CHECK(jl.phonemes[i].start == tg.phonemes[i].start);
    CHECK(jl.phonemes[i].end == tg.phonemes[i].end);
    CHECK(jl.phonemes[i].word == tg.phonemes[i].word);
    CHECK(jl.phonemes[i].word_first == tg.phonemes[i].word_first);
    CHECK(jl.phonemes[i].word_last == tg.phonemes[i].word_last);
    CHECK(jl.phonemes[i].destressed_word == tg.phonemes[i].destressed_word);
  }
  REQUIRE(jl.words.size() == tg.words.size());
  for (std::size_t w = 0; w < tg.words.size(); ++w) {
    CHECK(jl.words[w].text == tg.words[w].text);
    CHECK(jl.words[w].start == tg.words[w].start);
    CHECK(jl.words[w].end == tg.words[w].end);
    CHECK(jl.words[w].destressed == tg.words[w].destressed);
  }
  CHECK(jl.duration == tg.duration);
}

TEST_CASE("the paper's 'what' (Appendix A.1) in Apple notation, with comments and gaps",
          "[sources][jsonl]") {
  const std::string text =
      "# Appendix A.1: w 2.49-2.54, 1UX 2.54-2.83, t 2.83-3.01\n"
      "\n"
      "{\"phoneme\":\"w\",\"start\":2.49,\"end\":2.54,\"word\":\"what\",\"word_index\":0,\"notation\":\"apple\"}\n"
      "{\"phoneme\":\"1UX\",\"start\":2.54,\"end\":2.83,\"word\":\"what\",\"word_index\":0,\"notation\":\"apple\"}\r\n"
      "{\"phoneme\":\"t\",\"start\":2.83,\"end\":3.01,\"word\":\"what\",\"word_index\":0,\"notation\":\"apple\",\"word_last\":true}\n";
  const AlignedSpeech a = parse_phoneme_events_jsonl(text, "what");
  REQUIRE(a.phonemes.size() == 4);  // leading Silence 0 .. 2.49, then w UX t
  CHECK(a.phonemes[0].phoneme == Phoneme::Silence);
  CHECK(a.phonemes[0].end.seconds == 2.49);
  CHECK(a.phonemes[1].phoneme == Phoneme::w);
  CHECK(a.phonemes[1].word_first);
  CHECK(a.phonemes[2].phoneme == Phoneme::UX);
  CHECK(a.phonemes[2].stress == Stress::Primary);
  CHECK(a.phonemes[3].phoneme == Phoneme::t);
  CHECK(a.phonemes[3].word_last);
  REQUIRE(a.words.size() == 1);
  CHECK(!a.words[0].destressed);  // "what" keeps the normal amplitude (paper's walkthrough)
  CHECK(a.words[0].start.seconds == 2.49);
  CHECK(a.words[0].end.seconds == 3.01);
  CHECK(a.duration.seconds == 3.01);
}

TEST_CASE("stress and destressed fields, notations", "[sources][jsonl]") {
  PhonemeEventLine l;
  REQUIRE(parse_phoneme_event_line(R"({"phoneme":"AH","start":0,"end":0.1,"stress":1})", l).empty());
  CHECK(l.is_event);
  CHECK(l.events[0].phoneme == Phoneme::UX);  // CMUdict: AH1 is the stressed strut vowel
  CHECK(l.events[0].stress == Stress::Primary);

  // Stress that contradicts the label's own digit is an error, not a silent choice.
  CHECK_THAT(parse_phoneme_event_line(R"({"phoneme":"AA1","start":0,"end":0.1,"stress":0})", l),
             Catch::Contains("expected 1 as the label \"AA1\" says"));
  CHECK_THAT(parse_phoneme_event_line(R"({"phoneme":"M","start":0,"end":0.1,"stress":1})", l),
             Catch::Contains("only vowels carry stress"));

  REQUIRE(parse_phoneme_event_line(
              R"({"phoneme":"ə","notation":"ipa","start":1,"end":1.1,"word":"the","word_index":4})", l)
              .empty());
  CHECK(l.events[0].phoneme == Phoneme::AX);
  CHECK(l.events[0].destressed_word);  // "the" is a function word
  CHECK(*l.word_index == 4);
  CHECK(l.word == "the");

  REQUIRE(parse_phoneme_event_line(
              R"({"phoneme":"ə","notation":"ipa","start":1,"end":1.1,"word":"the","word_index":4,"destressed":false})", l)
              .empty());
  CHECK(!l.events[0].destressed_word);

  // espeak A@ spells two phonemes: the line gives both, 60 % / 40 % (phoneme_timeline.h).
  REQUIRE(parse_phoneme_event_line(R"({"phoneme":"A@","notation":"espeak","start":1,"end":2})", l).empty());
  REQUIRE(l.count == 2);
  CHECK(l.events[0].phoneme == Phoneme::AA);
  CHECK(l.events[1].phoneme == Phoneme::r);
  CHECK(l.events[0].end.seconds == Approx(1.6).epsilon(1e-12));
  CHECK(l.events[1].start == l.events[0].end);
  CHECK(l.events[1].end.seconds == 2.0);

  // "stress_known": false (a recognizer's events): the digit only spells the vowel.
  REQUIRE(parse_phoneme_event_line(R"({"phoneme":"AH0","start":0,"end":0.1,"stress_known":false})", l).empty());
  CHECK(l.events[0].phoneme == Phoneme::AX);
  CHECK_FALSE(l.events[0].stress_known);
  REQUIRE(parse_phoneme_event_line(R"({"phoneme":"AH0","start":0,"end":0.1})", l).empty());
  CHECK(l.events[0].stress_known);
  CHECK_THAT(parse_phoneme_event_line(R"({"phoneme":"AH","start":0,"end":0.1,"stress":0,"stress_known":false})", l),
             Catch::Contains("contradicts the stated \"stress\""));
  CHECK_THAT(parse_phoneme_event_line(R"({"phoneme":"AH0","start":0,"end":0.1,"stress_known":"no"})", l),
             Catch::Contains("stress_known"));

  // Pauses in every notation; Apple's breath stays breath.
  REQUIRE(parse_phoneme_event_line(R"({"phoneme":"sp","start":0,"end":0.1})", l).empty());
  CHECK(l.events[0].phoneme == Phoneme::Silence);
  REQUIRE(parse_phoneme_event_line(R"({"phoneme":"@","notation":"apple","start":0,"end":0.1})", l).empty());
  CHECK(l.events[0].phoneme == Phoneme::Breath);
}

TEST_CASE("the single-line parser: skip lines, errors as strings, never throws", "[sources][jsonl]") {
  PhonemeEventLine l;
  CHECK(parse_phoneme_event_line("", l).empty());
  CHECK(!l.is_event);
  CHECK(parse_phoneme_event_line("   # a comment", l).empty());
  CHECK(!l.is_event);
  const char* bad[] = {
      "{",
      "null",
      "{\"phoneme\": 3, \"start\": 0, \"end\": 1}",
      "{\"phoneme\": \"AA1\", \"start\": -1, \"end\": 1}",
      "{\"phoneme\": \"AA1\", \"start\": 0, \"end\": 1e999}",
      "{\"phoneme\": \"AA1\", \"start\": 0, \"end\": 1, \"word_index\": -2}",
      "{\"phoneme\": \"AA1\", \"start\": 0, \"end\": 1, \"word_index\": 1.5}",
      "{\"phoneme\": \"AA1\", \"start\": 0, \"end\": 1, \"word\": \"a\"}",
      "{\"phoneme\": \"AA1\", \"start\": 0, \"end\": 1, \"notation\": \"klingon\"}",
      "{\"phoneme\": \"AA1\", \"start\": 0, \"end\": 1, \"destressed\": \"yes\"}",
      "{\"phoneme\": \"AA1\", \"start\": 0, \"end\": 1, \"stress\": 7}",
      "{\"phoneme\": \"aa\", \"notation\": \"apple\", \"start\": 0, \"end\": 1}",
  };
  for (const char* line : bad) {
    INFO(line);
    std::string error;
    REQUIRE_NOTHROW(error = parse_phoneme_event_line(line, l));
    CHECK(!error.empty());
    const bool says_what = error.rfind("expected", 0) == 0 || error.rfind("field", 0) == 0 ||
                           error.rfind("unknown", 0) == 0;
    CHECK(says_what);
  }
}

TEST_CASE("a boundary written with too few decimals is one boundary: no overlap, no gap", "[sources][jsonl]") {
  // The M starts 50 us before the vowel ends (rounding), the AA 1 us after the M ends: both are
  // within the 0.1 ms tolerance, so each start is the previous end and every phoneme is kept.
  const AlignedSpeech s = parse_phoneme_events_jsonl(
      "{\"phoneme\":\"AH1\",\"start\":0,\"end\":0.10005}\n"
      "{\"phoneme\":\"M\",\"start\":0.1,\"end\":0.2}\n"
      "{\"phoneme\":\"AA1\",\"start\":0.200001,\"end\":0.3}\n",
      "rounded.jsonl");
  REQUIRE(s.phonemes.size() == 3);
  CHECK(s.phonemes[1].phoneme == Phoneme::m);
  CHECK(s.phonemes[1].start == s.phonemes[0].end);
  CHECK(s.phonemes[2].start == s.phonemes[1].end);
}

TEST_CASE("a line nested 70 000 deep is refused with a short message, without recursing",
          "[sources][jsonl]") {
  PhonemeEventLine l;
  const std::string deep = std::string(70000, '[') + std::string(70000, ']');
  std::string error;
  REQUIRE_NOTHROW(error = parse_phoneme_event_line(deep, l));
  CHECK_THAT(error, Catch::Contains("nested more than 64 levels deep"));
  const std::string in_field = "{\"phoneme\":" + deep + ",\"start\":0,\"end\":1}";
  REQUIRE_NOTHROW(error = parse_phoneme_event_line(in_field, l));
  CHECK_THAT(error, Catch::Contains("nested more than 64 levels deep"));
  // A shallow container in a field is named by its size, not printed.
  REQUIRE_NOTHROW(error = parse_phoneme_event_line(R"({"phoneme":[[1,2],[3]],"start":0,"end":1})", l));
  CHECK_THAT(error, Catch::Contains("found array of 2 values"));
  // A long string is cut before it is quoted.
  REQUIRE_NOTHROW(error = parse_phoneme_event_line("{\"phoneme\":\"AA1\",\"start\":\"" +
                                                       std::string(1 << 20, 'x') + "\",\"end\":1}", l));
  CHECK(error.size() < 200);
  // The whole-file reader reports it at its line.
  CHECK_THROWS_WITH(parse_phoneme_events_jsonl("{\"phoneme\":\"sil\",\"start\":0,\"end\":1}\n" + deep + "\n", "deep.jsonl"),
                    Catch::Contains("deep.jsonl:2"));
}

TEST_CASE("word flags stated on lines are checked against the word numbering", "[sources][jsonl]") {
  const std::string text =
      "{\"phoneme\":\"M\",\"start\":0,\"end\":0.1,\"word\":\"me\",\"word_index\":0}\n"
      "{\"phoneme\":\"IY1\",\"start\":0.1,\"end\":0.2,\"word\":\"me\",\"word_index\":0,\"word_last\":false}\n";
  CHECK_THROWS_WITH(parse_phoneme_events_jsonl(text, "flags"),
                    Catch::StartsWith("flags:2: field \"word_last\": expected true"));
  const std::string renamed =
      "{\"phoneme\":\"M\",\"start\":0,\"end\":0.1,\"word\":\"me\",\"word_index\":0}\n"
      "{\"phoneme\":\"IY1\",\"start\":0.1,\"end\":0.2,\"word\":\"my\",\"word_index\":0}\n";
  CHECK_THROWS_WITH(parse_phoneme_events_jsonl(renamed, "renamed"),
                    Catch::StartsWith("renamed:2: expected word \"me\" for word_index 0"));
}

TEST_CASE("a word's first line decides whether it is de-stressed", "[sources][jsonl]") {
  const std::string text =
      "{\"phoneme\":\"DH\",\"start\":0,\"end\":0.1,\"word\":\"the\",\"word_index\":0}\n"
      "{\"phoneme\":\"AH0\",\"start\":0.1,\"end\":0.2,\"word\":\"the\",\"word_index\":0,\"destressed\":false}\n";
  CHECK_THROWS_WITH(parse_phoneme_events_jsonl(text, "the"),
                    Catch::StartsWith("the:2: field \"destressed\": expected true"));
  const std::string stressed =
      "{\"phoneme\":\"DH\",\"start\":0,\"end\":0.1,\"word\":\"the\",\"word_index\":0,\"destressed\":false}\n"
      "{\"phoneme\":\"AH0\",\"start\":0.1,\"end\":0.2,\"word\":\"the\",\"word_index\":0}\n"
      "{\"phoneme\":\"K\",\"start\":0.3,\"end\":0.4,\"word\":\"cat\",\"word_index\":2}\n";
  const AlignedSpeech a = parse_phoneme_events_jsonl(stressed, "stressed");
  REQUIRE(a.words.size() == 2);  // word_index may skip (0, 2): words are numbered in order
  CHECK(!a.words[0].destressed);
  CHECK(!a.phonemes[0].destressed_word);
  CHECK(!a.phonemes[1].destressed_word);
  REQUIRE(a.phonemes.size() == 4);  // DH AX, Silence 0.2 .. 0.3, K
  CHECK(a.phonemes[2].phoneme == Phoneme::Silence);
  CHECK(a.phonemes[3].word == 1);
  CHECK(a.phonemes[3].word_first);
  CHECK(a.phonemes[3].word_last);
}
