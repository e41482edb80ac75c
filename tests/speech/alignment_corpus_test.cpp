// Transcript alignment on the dev corpus: each TextGrid's own phone sequence (grouped by its
// words) is re-aligned to the audio and compared with the TextGrid's boundaries.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

#include "support/pocketsphinx_test_corpus.h"
#include "runtime/speech/phone_alignment.h"
#include "runtime/speech/pocketsphinx_scoring.h"

using namespace jali;
using namespace jali::speech;

namespace {

struct Figures {
  std::size_t n = 0;
  double abs_sum = 0, signed_sum = 0, max_abs = 0;
  std::size_t within20 = 0;
  void add(const std::vector<double>& errs) {
    for (double e : errs) {
      ++n;
      abs_sum += std::abs(e);
      signed_sum += e;
      max_abs = std::max(max_abs, std::abs(e));
      within20 += std::abs(e) <= 20.0 ? 1 : 0;
    }
  }
  double mae() const { return n ? abs_sum / n : 0.0; }
};

void print_row(const char* name, const Figures& f) {
  std::printf("%-26s %4zu %8.1f %8.1f %8.1f %6.0f%%\n", name, f.n, f.mae(), f.n ? f.signed_sum / f.n : 0.0,
              f.max_abs, f.n ? 100.0 * f.within20 / f.n : 0.0);
}

}  // namespace

TEST_CASE("alignment: TextGrid phone sequences re-aligned on the corpus", "[speech][alignment][corpus]") {
  const auto corpus = jali::test::load_corpus();
  REQUIRE(corpus.size() >= 7);
  for (bool centre : {false, true}) {
    AlignmentConfig config;
    config.centre_boundaries = centre;
    std::printf("\nalignment boundary error (ms), boundaries %s\n", centre ? "between window centres" : "at frame starts");
    std::printf("%-26s %4s %8s %8s %8s %7s\n", "utterance", "n", "MAE", "bias", "max", "<=20ms");
    Figures synthetic, human;
    for (const auto& u : corpus) {
      const auto words = alignment_words(u.truth);
      const AlignedSpeech hyp = align_phonemes(u.clip, words, config);
      // Same phones, same words, contiguous cover of the clip.
      REQUIRE(phone_string(hyp) == phone_string(u.truth));
      REQUIRE(hyp.words.size() == u.truth.words.size());
      REQUIRE(hyp.phonemes.front().start.seconds == 0.0);
      REQUIRE(hyp.phonemes.back().end.seconds == Approx(u.clip.duration_seconds()));
      for (std::size_t i = 1; i < hyp.phonemes.size(); ++i)
        REQUIRE(hyp.phonemes[i].start == hyp.phonemes[i - 1].end);
      Figures f;
      f.add(jali::test::boundary_errors_ms(u, hyp));
      (u.synthetic() ? synthetic : human).add(jali::test::boundary_errors_ms(u, hyp));
      print_row(u.name.c_str(), f);
    }
    print_row("ALL synthetic", synthetic);
    print_row("human (vs automatic TG)", human);
    if (centre) {
      // Acceptance: mean absolute boundary error <= 20 ms on the synthetic files.
      CHECK(synthetic.mae() <= 20.0);
    }
  }
}

TEST_CASE("alignment: corpus transcripts through espeak-ng G2P", "[speech][alignment][corpus][g2p]") {
  const auto corpus = jali::test::load_corpus();
  std::printf("\nG2P transcript alignment: word boundary error against the TextGrid words (ms)\n");
  std::printf("%-26s %4s %8s %8s %8s %7s\n", "utterance", "n", "MAE", "bias", "max", "<=20ms");
  Figures synthetic;
  for (const auto& u : corpus) {
    std::ifstream txt(jali::test::corpus(u.name + ".txt"));
    std::string text;
    std::getline(txt, text);
    const AlignedSpeech hyp = align_text(u.clip, text);
    REQUIRE(hyp.words.size() == u.truth.words.size());
    std::vector<double> errs;
    for (std::size_t w = 0; w < hyp.words.size(); ++w) {
      errs.push_back(1000.0 * (hyp.words[w].start.seconds - u.truth.words[w].start.seconds));
      errs.push_back(1000.0 * (hyp.words[w].end.seconds - u.truth.words[w].end.seconds));
    }
    Figures f;
    f.add(errs);
    if (u.synthetic()) synthetic.add(errs);
    print_row(u.name.c_str(), f);
    for (std::size_t i = 1; i < hyp.phonemes.size(); ++i) REQUIRE(hyp.phonemes[i].start == hyp.phonemes[i - 1].end);
  }
  print_row("ALL synthetic", synthetic);
  // espeak-ng's pronunciations differ from the TextGrids' (another synthesizer's lexicon) in
  // places, so word boundaries are looser than phone re-alignment; still within a few frames.
  CHECK(synthetic.mae() <= 40.0);
}

TEST_CASE("alignment: bad input is refused with a clear error", "[speech][alignment]") {
  const AudioClip clip = jali::test::corpus_clip("human_alsa_front_left");
  CHECK_THROWS_AS(align_phonemes(clip, std::vector<AlignmentWord>{}), std::invalid_argument);
  CHECK_THROWS_AS(align_phonemes(clip, std::vector<AlignmentWord>{{"uh", {}, false}}), std::invalid_argument);
  AlignmentConfig missing;
  missing.model.acoustic_model = "/nonexistent/en-us";
  const std::vector<AlignmentWord> words = {{"front", {{Phoneme::f, Stress::None}, {Phoneme::r, Stress::None},
                                                       {Phoneme::UX, Stress::Primary}, {Phoneme::n, Stress::None},
                                                       {Phoneme::t, Stress::None}}, false}};
  CHECK_THROWS_WITH(align_phonemes(clip, words, missing), Catch::Contains("/nonexistent/en-us"));
  // A word without phonemes keeps its place with an empty interval.
  std::vector<AlignmentWord> with_empty = words;
  with_empty.push_back({"-", {}, false});
  const AlignedSpeech a = align_phonemes(clip, with_empty);
  REQUIRE(a.words.size() == 2);
  CHECK(a.words[1].start == a.words[1].end);
  CHECK(a.words[1].start == a.words[0].end);
}
