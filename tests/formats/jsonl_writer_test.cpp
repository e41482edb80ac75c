// The JSON lines writers (phoneme_events_jsonl_writer.h): what they write reads back as the
// speech they were given, through the file reader every --phonemes option uses.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "coarticulation/vocabulary/phoneme_classes.h"
#include "runtime/formats/output_file.h"
#include "runtime/formats/phoneme_events_jsonl.h"
#include "runtime/formats/phoneme_events_jsonl_writer.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/formats/textgrid_reader.h"
#include "support/scratch_dir.h"
#include "test_helpers.h"

using namespace jali;

namespace {

// Writes `text` to a file and reads it back as any --phonemes file is read.
AlignedSpeech through_file(const std::string& text, const std::string& name) {
  const test::ScratchDir scratch("jsonl-writer");
  const auto path = scratch.path() / name;
  write_output(path.string(), text);
  return read_phoneme_file(path.string());
}

}  // namespace

TEST_CASE("phoneme_events_to_jsonl reads back as the speech it was given, bit for bit",
          "[sources][jsonl][writer]") {
  for (const char* name : {"espeak_bilabial", "festival_slt_question", "flite_slt_fricative"}) {
    INFO(name);
    const AlignedSpeech original = read_textgrid_file(test::corpus(std::string(name) + ".TextGrid"));
    REQUIRE_FALSE(original.words.empty());
    const std::string text = phoneme_events_to_jsonl(original, "written by the round-trip test");
    CHECK(text.rfind("# written by the round-trip test\n", 0) == 0);
    const AlignedSpeech back = through_file(text, std::string(name) + ".jsonl");
    REQUIRE(back.phonemes.size() == original.phonemes.size());
    for (std::size_t i = 0; i < original.phonemes.size(); ++i) {
      INFO("event " << i);
      const PhonemeEvent& a = original.phonemes[i];
      const PhonemeEvent& b = back.phonemes[i];
      CHECK(b.phoneme == a.phoneme);
      CHECK(b.stress == a.stress);
      CHECK(b.start == a.start);
      CHECK(b.end == a.end);
      CHECK(b.word == a.word);
      CHECK(b.word_first == a.word_first);
      CHECK(b.word_last == a.word_last);
      CHECK(b.destressed_word == a.destressed_word);
    }
    REQUIRE(back.words.size() == original.words.size());
    for (std::size_t w = 0; w < original.words.size(); ++w) {
      CHECK(back.words[w].text == original.words[w].text);
      CHECK(back.words[w].start == original.words[w].start);
      CHECK(back.words[w].end == original.words[w].end);
      CHECK(back.words[w].destressed == original.words[w].destressed);
    }
    CHECK(back.duration == original.duration);
    // Written again, the speech read back gives the same text: nothing drifts.
    CHECK(phoneme_events_to_jsonl(back, "written by the round-trip test") == text);
  }
}

TEST_CASE("recognized_events_to_jsonl reads back to the microsecond, with its available times",
          "[sources][jsonl][writer]") {
  const AlignedSpeech aligned = read_textgrid_file(test::corpus("espeak_bilabial.TextGrid"));
  std::vector<double> available;
  for (const PhonemeEvent& e : aligned.phonemes) available.push_back(e.end.seconds + 0.125);
  const std::string text = recognized_events_to_jsonl(aligned.phonemes, available);
  CHECK(text.find("\"available\":") != std::string::npos);

  const AlignedSpeech back = through_file(text, "recognized.jsonl");
  REQUIRE(back.phonemes.size() == aligned.phonemes.size());
  for (std::size_t i = 0; i < aligned.phonemes.size(); ++i) {
    INFO("event " << i);
    CHECK(back.phonemes[i].phoneme == aligned.phonemes[i].phoneme);
    CHECK(back.phonemes[i].stress == aligned.phonemes[i].stress);
    CHECK(std::abs(back.phonemes[i].start.seconds - aligned.phonemes[i].start.seconds) <= 0.5e-6);
    CHECK(std::abs(back.phonemes[i].end.seconds - aligned.phonemes[i].end.seconds) <= 0.5e-6);
  }
  // Times already at microseconds are kept exactly: writing the speech read back, with the
  // available times as written, gives the same text.
  std::vector<double> written_available;
  std::size_t at = 0;
  while ((at = text.find("\"available\":", at)) != std::string::npos) {
    at += 12;
    written_available.push_back(std::stod(text.substr(at)));
  }
  CHECK(recognized_events_to_jsonl(back.phonemes, written_available) == text);
  CHECK(text.find("stress_known") == std::string::npos);  // aligned events: stress known

  // A recognizer's events (stress unknown) say so, and read back the same.
  std::vector<PhonemeEvent> recognized = aligned.phonemes;
  for (PhonemeEvent& e : recognized) e.stress_known = false;
  const std::string rec_text = recognized_events_to_jsonl(recognized, available);
  const AlignedSpeech rec_back = through_file(rec_text, "recognized-unknown.jsonl");
  REQUIRE(rec_back.phonemes.size() == recognized.size());
  for (const PhonemeEvent& e : rec_back.phonemes)
    if (!is(e.phoneme, kPause)) CHECK_FALSE(e.stress_known);  // a pause has no stress to know
  CHECK_THROWS_AS(recognized_events_to_jsonl(aligned.phonemes, std::vector<double>(1, 0.0)),
                  std::invalid_argument);
}
