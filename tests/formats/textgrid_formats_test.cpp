// One alignment, many spellings of the file: long vs short text format, UTF-8 with/without BOM,
// UTF-16 LE/BE, IPA labels, JSON lines: all must give the same AlignedSpeech.
#include <catch2/catch.hpp>
#include <string>

#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_events_jsonl.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/formats/textgrid.h"
#include "runtime/formats/textgrid_reader.h"
#include "test_helpers.h"

using namespace jali;

namespace {

void require_same_events(const AlignedSpeech& a, const AlignedSpeech& b) {
  REQUIRE(a.phonemes.size() == b.phonemes.size());
  for (std::size_t i = 0; i < a.phonemes.size(); ++i) {
    INFO("event " << i);
    const PhonemeEvent& x = a.phonemes[i];
    const PhonemeEvent& y = b.phonemes[i];
    CHECK(x.phoneme == y.phoneme);
    CHECK(x.stress == y.stress);
    CHECK(x.start == y.start);
    CHECK(x.end == y.end);
    CHECK(x.word == y.word);
    CHECK(x.word_first == y.word_first);
    CHECK(x.word_last == y.word_last);
    CHECK(x.destressed_word == y.destressed_word);
  }
}

void require_same(const AlignedSpeech& a, const AlignedSpeech& b) {
  require_same_events(a, b);
  REQUIRE(a.words.size() == b.words.size());
  for (std::size_t w = 0; w < a.words.size(); ++w) {
    CHECK(a.words[w].text == b.words[w].text);
    CHECK(a.words[w].start == b.words[w].start);
    CHECK(a.words[w].end == b.words[w].end);
    CHECK(a.words[w].destressed == b.words[w].destressed);
  }
  CHECK(a.duration == b.duration);
}

}  // namespace

TEST_CASE("long, short, BOM and UTF-16 versions of one TextGrid give identical results",
          "[sources][textgrid][formats]") {
  const AlignedSpeech reference = read_textgrid_file(test::corpus("espeak_bilabial.TextGrid"));
  for (const char* variant : {"espeak_bilabial.short.TextGrid", "espeak_bilabial.utf8bom.TextGrid",
                              "espeak_bilabial.utf16le.TextGrid",
                              "espeak_bilabial.utf16be.TextGrid"}) {
    INFO(variant);
    const AlignedSpeech v = read_textgrid_file(test::variant(variant));
    CHECK(v.notation == "arpabet");
    require_same(reference, v);
    // read_phoneme_file recognises them by content.
    require_same(reference, read_phoneme_file(test::variant(variant)));
  }
}

TEST_CASE("the structure parser tells the formats apart and keeps line numbers",
          "[sources][textgrid][formats]") {
  const TextGrid lng = parse_textgrid_structure(
      test::read_file(test::corpus("espeak_bilabial.TextGrid")), "long");
  const TextGrid shrt = parse_textgrid_structure(
      test::read_file(test::variant("espeak_bilabial.short.TextGrid")), "short");
  CHECK(lng.format == TextGrid::Format::Long);
  CHECK(shrt.format == TextGrid::Format::Short);
  REQUIRE(lng.tiers.size() == 2);
  CHECK(lng.tiers[1].name == "phones");
  CHECK(lng.tiers[1].intervals.size() == 22);
  // Interval 1 of "phones": its xmin is 5 lines below the tier's name (name, xmin, xmax,
  // intervals: size, intervals [1]:, xmin); the tier's line is its class, one above the name.
  const long name_line = test::line_of(test::corpus("espeak_bilabial.TextGrid"), "name = \"phones\"");
  CHECK(lng.tiers[1].intervals[0].line == name_line + 5);
  CHECK(lng.tiers[1].line == name_line - 1);
}

TEST_CASE("Praat text details: comments, doubled quotes, multi-line labels, point tiers, CRLF",
          "[sources][textgrid][formats]") {
  const std::string text =
      "File type = \"ooTextFile\"\r\n"
      "Object class = \"TextGrid\"\r\n"
      "\r\n"
      "0 0.5 <exists> 3   ! xmin xmax tiers size\r\n"
      "\"TextTier\" \"bell\" 0 0.5 1\r\n"
      "0.25 \"ding\"\r\n"
      "\"IntervalTier\" \"Words\" 0 0.5 2\r\n"
      "0 0.3 \"say \"\"hi\"\"\"\r\n"
      "0.3 0.5 \"\"\r\n"
      "\"IntervalTier\" \"PHONES\" 0 0.5 3\r\n"
      "0 0.1 \"S\"\r\n"
      "0.1 0.3 \"EY1\"\r\n"
      "0.3 0.5 \"sp\"\r\n";
  const TextGrid g = parse_textgrid_structure(text, "inline");
  CHECK(g.format == TextGrid::Format::Short);
  REQUIRE(g.tiers.size() == 3);
  CHECK(g.tiers[0].kind == TextGridTier::Kind::Point);
  REQUIRE(g.tiers[0].points.size() == 1);
  CHECK(g.tiers[0].points[0].time == 0.25);
  CHECK(g.tiers[0].points[0].mark == "ding");
  CHECK(g.tiers[1].intervals[0].text == "say \"hi\"");
  CHECK(g.tiers[2].intervals[1].line == 12);

  // Tier names match case-insensitively; the point tier is ignored.
  const AlignedSpeech a = parse_textgrid(text, "inline");
  REQUIRE(a.words.size() == 1);
  CHECK(a.words[0].text == "say \"hi\"");
  REQUIRE(a.phonemes.size() == 3);
  CHECK(a.phonemes[0].phoneme == Phoneme::s);
  CHECK(a.phonemes[1].phoneme == Phoneme::EY);
  CHECK(a.phonemes[1].stress == Stress::Primary);
  CHECK(a.phonemes[1].word_last);
  CHECK(a.phonemes[2].phoneme == Phoneme::Silence);

  // A label may span lines; line numbers after it count them.
  const std::string multiline =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0 1 <exists> 1\n"
      "\"IntervalTier\" \"phones\" 0 1 2\n0 0.5 \"M\"\n0.5 1 \"a\nb\"\n";
  const TextGrid m = parse_textgrid_structure(multiline, "multiline");
  CHECK(m.tiers[0].intervals[1].text == "a\nb");
  // The second interval has an unknown label "a\nb": the error names line 6.
  try {
    parse_textgrid(multiline, "multiline");
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).rfind("multiline:6: unknown phoneme label", 0) == 0);
  }
}

TEST_CASE("tier choice: MFA speaker prefixes, a single unnamed tier, no words tier",
          "[sources][textgrid][tiers]") {
  auto grid = [](const std::string& tiers, int n) {
    return "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0 0.4 <exists> " +
           std::to_string(n) + "\n" + tiers;
  };
  const std::string mfa = grid(
      "\"IntervalTier\" \"spk1 - words\" 0 0.4 1\n0 0.4 \"me\"\n"
      "\"IntervalTier\" \"spk1 - phones\" 0 0.4 2\n0 0.2 \"M\"\n0.2 0.4 \"IY1\"\n", 2);
  const AlignedSpeech a = parse_textgrid(mfa, "mfa");
  REQUIRE(a.words.size() == 1);
  CHECK(a.words[0].destressed);  // "me" is a function word
  CHECK(a.phonemes[0].destressed_word);

  // One interval tier with another name: it is the phones tier; no words.
  const AlignedSpeech single =
      parse_textgrid(grid("\"IntervalTier\" \"Mary\" 0 0.4 2\n0 0.2 \"M\"\n0.2 0.4 \"IY1\"\n", 1), "single");
  CHECK(single.words.empty());
  REQUIRE(single.phonemes.size() == 2);
  CHECK(single.phonemes[0].word == PhonemeEvent::kNoWord);
  CHECK(!single.phonemes[0].word_first);

  // Two speakers: refused (one speaker per file).
  const std::string two = grid(
      "\"IntervalTier\" \"a - phones\" 0 0.4 1\n0 0.4 \"M\"\n"
      "\"IntervalTier\" \"b - phones\" 0 0.4 1\n0 0.4 \"M\"\n", 2);
  CHECK_THROWS_WITH(parse_textgrid(two, "two"), Catch::Contains("second one") &&
                                                    Catch::StartsWith("two:6:"));
}

TEST_CASE("IPA labels: detected per file, stress from the marks, same result as ARPAbet",
          "[sources][textgrid][ipa]") {
  const AlignedSpeech arpa = read_textgrid_file(test::corpus("espeak_bilabial.TextGrid"));
  for (const char* variant : {"espeak_bilabial.ipa.TextGrid", "espeak_bilabial.ipa.utf16le.TextGrid"}) {
    INFO(variant);
    const AlignedSpeech ipa = read_textgrid_file(test::variant(variant));
    CHECK(ipa.notation == "ipa");
    require_same(arpa, ipa);
  }
}

TEST_CASE("a label spelling two phonemes splits its interval as documented",
          "[sources][textgrid][split]") {
  // IPA syllabic n (button): AX + n, the schwa gets 35 %.
  const std::string text =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0 1 <exists> 2\n"
      "\"IntervalTier\" \"words\" 0 1 1\n0 1 \"button\"\n"
      "\"IntervalTier\" \"phones\" 0 1 4\n0 0.2 \"b\"\n0.2 0.4 \"ˈʌ\"\n0.4 0.6 \"ʔ\"\n0.6 1 \"n̩\"\n";
  const AlignedSpeech a = parse_textgrid(text, "button");
  CHECK(a.notation == "ipa");
  REQUIRE(a.phonemes.size() == 5);
  CHECK(a.phonemes[1].phoneme == Phoneme::UX);
  CHECK(a.phonemes[1].stress == Stress::Primary);
  CHECK(a.phonemes[3].phoneme == Phoneme::AX);
  CHECK(a.phonemes[4].phoneme == Phoneme::n);
  CHECK(a.phonemes[3].start.seconds == 0.6);
  CHECK(a.phonemes[3].end.seconds == Approx(0.6 + 0.35 * 0.4).epsilon(1e-12));
  CHECK(a.phonemes[4].start == a.phonemes[3].end);
  CHECK(a.phonemes[4].end.seconds == 1.0);
  CHECK(a.phonemes[4].word_last);
  CHECK(!a.phonemes[3].word_last);
}

TEST_CASE("gaps between intervals become Silence, consecutive pauses merge",
          "[sources][textgrid][pauses]") {
  const std::string text =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0 1 <exists> 1\n"
      "\"IntervalTier\" \"phones\" 0.1 0.9 5\n"
      "0.1 0.2 \"sil\"\n0.2 0.3 \"\"\n0.3 0.4 \"M\"\n0.5 0.6 \"IY1\"\n0.6 0.9 \"spn\"\n";
  const AlignedSpeech a = parse_textgrid(text, "gaps");
  REQUIRE(a.phonemes.size() == 5);
  CHECK(a.phonemes[0].phoneme == Phoneme::Silence);  // 0 .. 0.3: leading gap + sil + ""
  CHECK(a.phonemes[0].start.seconds == 0.0);
  CHECK(a.phonemes[0].end.seconds == 0.3);
  CHECK(a.phonemes[1].phoneme == Phoneme::m);
  CHECK(a.phonemes[2].phoneme == Phoneme::Silence);  // the gap 0.4 .. 0.5
  CHECK(a.phonemes[2].start.seconds == 0.4);
  CHECK(a.phonemes[2].end.seconds == 0.5);
  CHECK(a.phonemes[4].phoneme == Phoneme::Silence);  // spn + trailing gap to xmax
  CHECK(a.phonemes[4].end.seconds == 1.0);
  CHECK(a.duration.seconds == 1.0);
}
