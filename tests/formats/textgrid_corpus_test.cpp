// Every TextGrid of the dev corpus reads, and gives what the corpus's independent side files
// (NAME.native.tsv: the synthesizer's own segmentation; NAME.txt: the transcript) say.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "runtime/formats/textgrid_reader.h"
#include "test_helpers.h"

using namespace jali;

namespace {

const char* const kCorpus[] = {"espeak_bilabial",       "espeak_loud_emphatic",
                               "festival_kal_bilabial", "festival_slt_question",
                               "flite_slt_fricative",   "human_alsa_front_left",
                               "human_librivox_0880"};

// The TextGrid's own xmax (line 5 of the long format), read without the code under test.
double file_xmax(const std::string& name) {
  const std::string text = test::read_file(test::corpus(name + ".TextGrid"));
  const auto at = text.find("xmax = ");
  return std::strtod(text.c_str() + at + 7, nullptr);
}

}  // namespace

TEST_CASE("every corpus TextGrid reads with the segmentation, times and words of its side files",
          "[sources][textgrid][corpus]") {
  for (const char* name : kCorpus) {
    INFO(name);
    const AlignedSpeech a = read_textgrid_file(test::corpus(std::string(name) + ".TextGrid"));
    CHECK(a.notation == "arpabet");
    CHECK(a.duration.seconds == file_xmax(name));

    // Contiguous cover of 0 .. duration.
    REQUIRE(!a.phonemes.empty());
    CHECK(a.phonemes.front().start.seconds == 0.0);
    CHECK(a.phonemes.back().end.seconds == a.duration.seconds);
    for (std::size_t i = 1; i < a.phonemes.size(); ++i) {
      CHECK(a.phonemes[i].start == a.phonemes[i - 1].end);
      CHECK(a.phonemes[i].end > a.phonemes[i].start);
      // Consecutive pauses are merged.
      CHECK(!(is(a.phonemes[i].phoneme, kPause) && is(a.phonemes[i - 1].phoneme, kPause)));
    }

    // Non-pause phonemes = the non-empty rows of native.tsv, same labels, stress and times.
    std::vector<const PhonemeEvent*> spoken;
    for (const PhonemeEvent& e : a.phonemes)
      if (!is(e.phoneme, kPause)) spoken.push_back(&e);
    std::vector<test::NativeRow> rows;
    for (const auto& r : test::native_rows(name))
      if (!r.phone.empty()) rows.push_back(r);
    REQUIRE(spoken.size() == rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      INFO("phone " << i << " " << rows[i].phone);
      const auto expected = from_arpabet(rows[i].phone);
      REQUIRE(expected);
      REQUIRE(expected->count == 1);
      CHECK(spoken[i]->phoneme == expected->items[0].phoneme);
      const char digit = rows[i].phone.back();
      const Stress stress = digit >= '0' && digit <= '2' ? static_cast<Stress>(digit - '0')
                                                         : Stress::None;
      CHECK(spoken[i]->stress == stress);
      CHECK(spoken[i]->start.seconds == std::strtod(rows[i].start.c_str(), nullptr));
      CHECK(spoken[i]->end.seconds == std::strtod(rows[i].end.c_str(), nullptr));
    }

    // Words = the transcript's words, each spanning exactly its phonemes, flags at the ends.
    const auto words = test::transcript_words(name);
    REQUIRE(a.words.size() == words.size());
    for (std::size_t w = 0; w < words.size(); ++w) {
      INFO("word " << w << " " << words[w]);
      CHECK(a.words[w].text == words[w]);
      const PhonemeEvent* first = nullptr;
      const PhonemeEvent* last = nullptr;
      int firsts = 0, lasts = 0;
      for (const PhonemeEvent& e : a.phonemes) {
        if (e.word != w) continue;
        if (!first) first = &e;
        last = &e;
        firsts += e.word_first;
        lasts += e.word_last;
        CHECK(e.destressed_word == a.words[w].destressed);
      }
      REQUIRE(first);
      CHECK(first->word_first);
      CHECK(last->word_last);
      CHECK(firsts == 1);
      CHECK(lasts == 1);
      CHECK(first->start == a.words[w].start);
      CHECK(last->end == a.words[w].end);
    }
    for (const PhonemeEvent& e : a.phonemes)
      if (is(e.phoneme, kPause)) CHECK(e.word == PhonemeEvent::kNoWord);
  }
}

TEST_CASE("espeak_bilabial: stresses, function words and the first phonemes as the paper names them",
          "[sources][textgrid][corpus]") {
  const AlignedSpeech a = read_textgrid_file(test::corpus("espeak_bilabial.TextGrid"));
  // "Bob bought my mom a pumpkin pie." — "my" and "a" are de-stressed function words.
  REQUIRE(a.words.size() == 7);
  const bool expected_destressed[7] = {false, false, true, false, true, false, false};
  for (int w = 0; w < 7; ++w) {
    INFO(a.words[static_cast<std::size_t>(w)].text);
    CHECK(a.words[static_cast<std::size_t>(w)].destressed == expected_destressed[w]);
  }
  // B AA1 B | B AO1 T | M AY0 | M AA1 M | AH0 | P AH1 M P K IH0 N | P AY1 | (pause)
  REQUIRE(a.phonemes.size() == 22);
  CHECK(a.phonemes[0].phoneme == Phoneme::b);
  CHECK(a.phonemes[0].word_first);
  CHECK(!a.phonemes[0].word_last);
  CHECK(a.phonemes[1].phoneme == Phoneme::AA);
  CHECK(a.phonemes[1].stress == Stress::Primary);
  CHECK(a.phonemes[7].phoneme == Phoneme::AY);  // "my" -> M AY0: espeak de-stresses it
  CHECK(a.phonemes[7].stress == Stress::None);
  CHECK(a.phonemes[7].destressed_word);
  CHECK(a.phonemes[7].word_last);
  // "a": espeak links the M of "mom" to it (M AH0); AH0 -> AX (schwa).
  CHECK(a.phonemes[10].phoneme == Phoneme::m);
  CHECK(a.phonemes[10].word_first);
  CHECK(a.phonemes[10].destressed_word);
  CHECK(a.phonemes[11].phoneme == Phoneme::AX);
  CHECK(!a.phonemes[11].word_first);
  CHECK(a.phonemes[11].word_last);
  CHECK(a.phonemes[13].phoneme == Phoneme::UX);  // pumpkin AH1 -> UX, stressed
  CHECK(a.phonemes[13].stress == Stress::Primary);
  CHECK(a.phonemes[21].phoneme == Phoneme::Silence);
  CHECK(a.phonemes[21].start.seconds == 1.842268);
  CHECK(a.phonemes[21].end.seconds == 1.849252);
}

TEST_CASE("secondary stress and leading/trailing pauses of the corpus", "[sources][textgrid][corpus]") {
  int secondary = 0;
  int labelled_2 = 0;  // phone labels ending in 2, counted in the raw text
  for (const char* name : kCorpus) {
    const std::string path = test::corpus(std::string(name) + ".TextGrid");
    const AlignedSpeech a = read_textgrid_file(path);
    for (const PhonemeEvent& e : a.phonemes) secondary += e.stress == Stress::Secondary;
    const std::string text = test::read_file(path);
    for (auto at = text.find("2\"\n"); at != std::string::npos; at = text.find("2\"\n", at + 1))
      ++labelled_2;
  }
  CHECK(labelled_2 >= 1);
  CHECK(secondary == labelled_2);

  const AlignedSpeech librivox = read_textgrid_file(test::corpus("human_librivox_0880.TextGrid"));
  // pocketsphinx alignment: speech starts at 0.22 s after a pause (native.tsv's first row).
  CHECK(librivox.phonemes.front().phoneme == Phoneme::Silence);
  CHECK(librivox.phonemes.front().end.seconds == 0.22);
  CHECK(librivox.phonemes[1].phoneme == Phoneme::h);
}
