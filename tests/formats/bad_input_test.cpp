// The bad-input matrix: every fixture in tests/data/bad/ is refused with one clear message
// "file:line: what was expected, what was found", the line being the one a text editor shows
// for the defect (found in the fixture by its content, not hard-coded).
#include <catch2/catch.hpp>
#include <string>

#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/formats/textgrid_reader.h"
#include "test_helpers.h"

using namespace jali;

namespace {

// Reads `name` with read_phoneme_file and returns the InputError's message ("" if none thrown).
std::string error_of(const std::string& name) {
  try {
    read_phoneme_file(test::bad(name));
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

std::string at(const std::string& name, long line) {
  return test::bad(name) + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
}

}  // namespace

TEST_CASE("truncated TextGrid: names the missing value and the end of file", "[sources][bad]") {
  const std::string e = error_of("truncated.TextGrid");
  CHECK_THAT(e, Catch::StartsWith(test::bad("truncated.TextGrid") + ":"));
  CHECK_THAT(e, Catch::Contains("expected 'xmax = <number>'") &&
                    Catch::Contains("interval 10 in tier \"phones\"") &&
                    Catch::Contains("found end of file"));
}

TEST_CASE("garbled TextGrid: missing xmax line, non-numeric times, wrong sizes", "[sources][bad]") {
  {
    // Interval 7 of phones lost its xmax line: the reader meets `text =` where xmax belongs.
    const std::string f = "missing_xmax.TextGrid";
    const long line = test::line_of(test::bad(f), "text = \"M\"", 1);
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, line)) &&
                                Catch::Contains("expected 'xmax = <number>'") &&
                                Catch::Contains("interval 7 in tier \"phones\"") &&
                                Catch::Contains("found 'text = \"M\"'"));
  }
  {
    const std::string f = "non_numeric_time.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, test::line_of(test::bad(f), "0.45l565"))) &&
                                Catch::Contains("expected 'xmax = <number>'") &&
                                Catch::Contains("found 'xmax = 0.45l565'"));
  }
  {
    const std::string f = "word_for_time.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, test::line_of(test::bad(f), "xmin = later"))) &&
                                Catch::Contains("expected 'xmin = <number>'") &&
                                Catch::Contains("xmin = later xmax = 0.451565'"));
  }
  {
    // words: "intervals: size = 10" but 8 given: interval 9 runs into the next tier's header.
    const std::string f = "size_mismatch.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, test::line_of(test::bad(f), "class = \"IntervalTier\"", 2))) &&
                                Catch::Contains("interval 9 in tier \"words\", declared size = 10") &&
                                Catch::Contains("found 'item [2]: class = \"IntervalTier\"'"));
  }
  {
    const std::string f = "size_mismatch_at_end.TextGrid";
    CHECK_THAT(error_of(f), Catch::Contains("interval 23 in tier \"phones\", declared size = 24") &&
                                Catch::Contains("found end of file"));
  }
  {
    const std::string f = "unterminated_string.TextGrid";
    // Praat strings may span lines: the quote is missed only at the end of the file, and the
    // message points back at the first string that spans lines.
    const long line = test::line_of(test::bad(f), "text = \"pie");
    CHECK_THAT(error_of(f), Catch::Contains("expected a closing '\"'") &&
                                Catch::Contains("starts at line " + std::to_string(line) + ":"));
  }
}

TEST_CASE("NaN and infinite times are refused with their spelling", "[sources][bad]") {
  {
    const std::string f = "nan_time.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, test::line_of(test::bad(f), "xmax = nan"))) &&
                                Catch::Contains("expected a finite time") &&
                                Catch::Contains("found 'nan'"));
  }
  {
    const std::string f = "inf_time.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, test::line_of(test::bad(f), "xmax = inf"))) &&
                                Catch::Contains("found 'inf'"));
  }
}

TEST_CASE("unknown phoneme labels are named with their line, never mapped", "[sources][bad]") {
  {
    const std::string f = "unknown_label.TextGrid";
    const long text_line = test::line_of(test::bad(f), "\"XX1\"");
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, text_line)) &&
                                Catch::Contains("unknown phoneme label \"XX1\"") &&
                                Catch::Contains("interval 5 of tier \"phones\""));
  }
  {
    const std::string f = "mixed_notation.TextGrid";
    const long text_line = test::line_of(test::bad(f), "\"AO1\"");
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, text_line)) &&
                                Catch::Contains("unknown phoneme label \"AO1\"") &&
                                Catch::Contains("IPA"));
  }
}

TEST_CASE("backwards and overlapping intervals", "[sources][bad]") {
  {
    const std::string f = "backwards_interval.TextGrid";
    const long line = test::line_of(test::bad(f), "xmin = 0.451565", 1);
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, line)) &&
                                Catch::Contains("interval 5 of tier \"phones\"") &&
                                Catch::Contains("expected xmax > xmin") &&
                                Catch::Contains("ends before it starts"));
  }
  {
    const std::string f = "overlapping_intervals.TextGrid";
    const long line = test::line_of(test::bad(f), "xmin = 0.40");
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, line)) &&
                                Catch::Contains("interval 6 of tier \"phones\"") &&
                                Catch::Contains("overlapping"));
  }
}

TEST_CASE("empty tiers, no phones tier, words tier not matching phones", "[sources][bad]") {
  {
    const std::string f = "empty_tier.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, test::line_of(test::bad(f), "class = \"IntervalTier\"", 2))) &&
                                Catch::Contains("empty tier (intervals: size = 0)"));
  }
  {
    const std::string f = "unaligned_tier.TextGrid";
    CHECK_THAT(error_of(f), Catch::Contains("found only pauses"));
  }
  {
    const std::string f = "no_phones_tier.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, 0)) &&
                                Catch::Contains("expected an IntervalTier named \"phones\"") &&
                                Catch::Contains("\"words\"") && Catch::Contains("\"syllables\""));
  }
  {
    // Phone M of "mom" (interval 11) now crosses the moved end of "mom" into "a".
    const std::string f = "words_mismatch.TextGrid";
    const long line = test::line_of(test::bad(f), "xmin = 0.838231", 1);
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, line)) &&
                                Catch::Contains("phone \"M\" (interval 11") &&
                                Catch::Contains("crosses the end of word \"mom\" at 0.85 s") &&
                                Catch::Contains("into \"a\""));
  }
  {
    const std::string f = "phone_outside_words.TextGrid";
    CHECK_THAT(error_of(f), Catch::Contains("phone \"M\" (interval 11") &&
                                Catch::Contains("lies in no word"));
  }
}

TEST_CASE("encodings: invalid UTF-8 and UTF-16 without a byte-order mark", "[sources][bad]") {
  {
    const std::string f = "invalid_utf8.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, test::line_of(test::bad(f), "text = \"b"))) &&
                                Catch::Contains("not valid UTF-8"));
  }
  {
    const std::string f = "utf16_without_bom.TextGrid";
    CHECK_THAT(error_of(f), Catch::StartsWith(at(f, 1)) && Catch::Contains("NUL character"));
  }
}

TEST_CASE("JSON lines: bad JSON, missing fields, wrong types, order, labels, words", "[sources][bad][jsonl]") {
  struct Case {
    const char* file;
    long line;
    const char* says;
  };
  const Case cases[] = {
      {"bad_json.jsonl", 5, "invalid JSON"},
      {"missing_field.jsonl", 4, "expected field \"end\" (seconds), found none"},
      {"wrong_type.jsonl", 6, "field \"start\": expected a number (seconds), found string \"0.323175\""},
      {"out_of_order.jsonl", 8, "expected events in time order"},
      {"unknown_phoneme.jsonl", 3, "unknown phoneme \"QQ1\""},
      {"word_index_backwards.jsonl", 10, "expected word_index 2 or greater (words in order), found 1"},
      {"backwards_event.jsonl", 1, "expected \"end\" > \"start\""},
      {"not_an_object.jsonl", 1, "expected a JSON object"},
      {"only_comments.jsonl", 0, "found none"},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    CHECK_THAT(error_of(c.file), Catch::StartsWith(at(c.file, c.line)) && Catch::Contains(c.says));
  }
}

TEST_CASE("files that are neither format, and missing files", "[sources][bad]") {
  CHECK_THROWS_WITH(read_phoneme_file(test::bad("does_not_exist.TextGrid")),
                    Catch::Contains("no such file"));
  CHECK_THROWS_WITH(read_phoneme_file(jali::test::corpus("espeak_bilabial.txt")),
                    Catch::Contains("expected a Praat TextGrid") && Catch::Contains("found neither"));
}
