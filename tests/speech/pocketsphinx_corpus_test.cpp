// The live recognizer on the dev corpus, fed as a device would deliver audio (10 ms blocks),
// scored against the TextGrids: phone error rate, frame-level viseme accuracy (our 21 visemes
// with a rest class; Rhubarb's 9 shapes) and lag (event availability - phoneme end, media time).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "coarticulation/viseme_table.h"
#include "support/pocketsphinx_test_corpus.h"
#include "runtime/speech/pocketsphinx_recognizer.h"
#include "runtime/speech/pocketsphinx_scoring.h"

using namespace jali;
using namespace jali::speech;

namespace {

constexpr double kFrame = 0.01;  // 10 ms scoring frames

struct Score {
  EditCounts edits;
  std::size_t frames = 0;
  double viseme_hits = 0, rhubarb_hits = 0;
  std::vector<double> lags_ms;
  void add(const EditCounts& e) {
    edits.substitutions += e.substitutions;
    edits.deletions += e.deletions;
    edits.insertions += e.insertions;
    edits.reference += e.reference;
  }
};

Score score(const jali::test::CorpusUtterance& u, const AlignedSpeech& hyp,
            const std::vector<TimedPhonemeEvent>& timed) {
  Score s;
  s.add(edit_distance(phone_string(u.truth), phone_string(hyp)));
  const auto& table = VisemeTable::defaults();
  const auto rv = frame_visemes(u.truth, table, kFrame);
  const auto hv = frame_visemes(hyp, table, kFrame);
  const auto rr = frame_rhubarb_shapes(u.truth, kFrame);
  const auto hr = frame_rhubarb_shapes(hyp, kFrame);
  s.frames = rv.size();
  s.viseme_hits = frame_agreement(rv, hv) * static_cast<double>(rv.size());
  s.rhubarb_hits = frame_agreement(rr, hr) * static_cast<double>(rr.size());
  for (const auto& t : timed) s.lags_ms.push_back(1000.0 * (t.available - t.event.end));
  return s;
}

void print_header() {
  std::printf("%-26s %5s %6s %7s %7s %7s %7s\n", "utterance", "ref", "PER", "vis21", "rhubarb", "lag50", "lag99");
}

void print_row(const std::string& name, const Score& s) {
  std::printf("%-26s %5zu %5.1f%% %6.1f%% %6.1f%% %5.0fms %5.0fms\n", name.c_str(), s.edits.reference,
              100.0 * s.edits.rate(), 100.0 * s.viseme_hits / s.frames, 100.0 * s.rhubarb_hits / s.frames,
              quantile(s.lags_ms, 0.5), quantile(s.lags_ms, 0.99));
}

void merge(Score& into, const Score& s) {
  into.add(s.edits);
  into.frames += s.frames;
  into.viseme_hits += s.viseme_hits;
  into.rhubarb_hits += s.rhubarb_hits;
  into.lags_ms.insert(into.lags_ms.end(), s.lags_ms.begin(), s.lags_ms.end());
}

}  // namespace

TEST_CASE("recognizer: corpus accuracy and lag, fed in 10 ms blocks", "[speech][recognizer][corpus]") {
  const auto corpus = jali::test::load_corpus();
  REQUIRE(corpus.size() >= 7);
  RecognizerConfig config;
  std::printf("\nrecognizer (allphone, stability %.0f ms, 10 ms blocks)\n", 1000 * config.stability_seconds);
  print_header();
  Score all, synthetic;
  for (const auto& u : corpus) {
    std::vector<TimedPhonemeEvent> timed;
    const std::size_t block = static_cast<std::size_t>(u.clip.sample_rate / 100);
    const AlignedSpeech hyp = recognize_clip(u.clip, config, block, &timed);
    // Contract: contiguous from 0 to the clip's end, availability never before the event's end.
    REQUIRE_FALSE(hyp.phonemes.empty());
    CHECK(hyp.phonemes.front().start.seconds == 0.0);
    CHECK(hyp.phonemes.back().end.seconds == Approx(u.clip.duration_seconds()));
    for (std::size_t i = 1; i < timed.size(); ++i) {
      REQUIRE(timed[i].event.start == timed[i - 1].event.end);
      REQUIRE(timed[i].available >= timed[i - 1].available);
    }
    for (const auto& t : timed) REQUIRE(t.available >= t.event.end);
    const Score s = score(u, hyp, timed);
    print_row(u.name, s);
    merge(all, s);
    if (u.synthetic()) merge(synthetic, s);
  }
  print_row("ALL synthetic", synthetic);
  print_row("ALL", all);
  // Sanity floors, far below the measured figures (docs/recognition.md): a broken recognizer
  // (wrong rate, wrong frame times, features off) lands near chance on both.
  CHECK(all.edits.rate() < 0.75);
  CHECK(all.rhubarb_hits / all.frames > 0.4);
}

TEST_CASE("recognizer: stability sweep (lag against accuracy)", "[speech][recognizer][corpus][.sweep]") {
  const auto corpus = jali::test::load_corpus();
  std::printf("\nstability sweep over the whole corpus, 10 ms blocks\n");
  std::printf("%-26s %5s %6s %7s %7s %7s %7s\n", "stability", "ref", "PER", "vis21", "rhubarb", "lag50", "lag99");
  for (double stability : {0.0, 0.04, 0.08, 0.12, 0.2, 0.4}) {
    RecognizerConfig config;
    config.stability_seconds = stability;
    Score all;
    for (const auto& u : corpus) {
      std::vector<TimedPhonemeEvent> timed;
      const AlignedSpeech hyp =
          recognize_clip(u.clip, config, static_cast<std::size_t>(u.clip.sample_rate / 100), &timed);
      merge(all, score(u, hyp, timed));
    }
    print_row(std::to_string(static_cast<int>(stability * 1000)) + " ms", all);
  }
  // The offline reference: the final path of one whole-clip utterance (no incremental commits).
  Score offline;
  for (const auto& u : corpus) {
    const AlignedSpeech hyp = recognize_clip(u.clip, RecognizerConfig{}, 0);
    merge(offline, score(u, hyp, {}));
  }
  print_row("whole clip (final path)", offline);
  CHECK(offline.frames > 0);
}
