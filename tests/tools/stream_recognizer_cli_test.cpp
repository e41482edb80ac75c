// `jali stream AUDIO` without --phonemes: the live recognizer run over the file. On every dev
// corpus file:
//  - the events it releases (--phonemes-out) are exactly those of recognize_clip() fed in the
//    same 256-sample blocks, with the same availability times: so its accuracy and lag are the
//    recognizer's (table printed: PER, frame viseme accuracy in our 21 visemes and Rhubarb's 9
//    shapes, lag p50/p99);
//  - the CSV is the same on two runs, and (one file) in --realtime mode;
//  - the CSV's frames (strongest viseme per frame) are scored against the TextGrid next to the
//    CSV that the TextGrid itself drives (released at each phoneme's end: the ceiling of the
//    rendering), at a look-ahead that covers the recognizer's lag (kLatencyMs; a hidden sweep
//    prints both against the look-ahead).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "coarticulation/notation.h"
#include "coarticulation/viseme_table.h"
#include "runtime/formats/audio_file.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/speech/pocketsphinx_recognizer.h"
#include "runtime/speech/pocketsphinx_scoring.h"
#include "tools/cli_support.h"

using namespace jali;
using namespace jali::speech;
using jali::test::run_jali;

namespace {

const char* const kCorpus[] = {"espeak_bilabial",       "espeak_loud_emphatic",  "festival_kal_bilabial",
                               "festival_slt_question", "flite_slt_fricative",   "human_alsa_front_left",
                               "human_librivox_0880"};
constexpr double kScoreFrame = 0.01;  // 10 ms scoring frames, as the recognizer's corpus test
constexpr double kFps = 60.0;         // jali stream's default frame rate
constexpr float kRestBelow = 0.25f;   // a CSV frame whose strongest viseme is weaker is "rest"
// Look-ahead for the scored CSVs. A phoneme reaches the stream at its end (TextGrid, aligner
// lag 0) or ~130 ms after it (recognizer); the pipeline renders a frame once the phoneme after
// next has ended, so shorter look-aheads leave frames neutral (the sweep shows how many).
constexpr int kLatencyMs = 700;

struct RecognizedLine {
  std::string phoneme;
  double start = 0, end = 0, available = 0;
};

std::vector<RecognizedLine> read_recognized(const std::filesystem::path& path) {
  std::vector<RecognizedLine> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    out.push_back({j.at("phoneme").get<std::string>(), j.at("start").get<double>(), j.at("end").get<double>(),
                   j.at("available").get<double>()});
  }
  return out;
}

// Strongest viseme of each CSV row (t, ja, li, jaw, then the 21 visemes), kVisemeCount = rest.
std::vector<int> csv_visemes(const std::string& csv) {
  std::vector<int> labels;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int i = 0; i < 4; ++i) std::getline(row, cell, ',');
    int best = kVisemeCount;
    float best_w = kRestBelow;
    for (int v = 0; v < kVisemeCount && std::getline(row, cell, ','); ++v) {
      const float w = std::stof(cell);
      if (w > best_w) {
        best_w = w;
        best = v;
      }
    }
    labels.push_back(best);
  }
  return labels;
}

// Ground-truth viseme at each frame time k / fps: frame_visemes labels frame centres, so the
// truth is shifted by half a frame first.
std::vector<int> truth_at_frame_times(const AlignedSpeech& truth, std::size_t frames) {
  AlignedSpeech shifted = truth;
  const double half = 0.5 / kFps;
  for (auto& p : shifted.phonemes) {
    p.start = p.start + half;
    p.end = p.end + half;
  }
  shifted.duration = shifted.duration + half;
  auto labels = frame_visemes(shifted, VisemeTable::defaults(), 1.0 / kFps);
  labels.resize(frames, kVisemeCount);
  return labels;
}

// Frame agreement with the TextGrid of the CSV the recognizer drives and of the CSV the
// TextGrid drives, both at `latency_ms`.
std::pair<double, double> csv_scores(const std::string& base, const AlignedSpeech& truth, int latency_ms,
                                     const std::filesystem::path& dir, std::string* recognized_csv = nullptr) {
  const auto rec = dir / "rec.csv", tg = dir / "tg.csv";
  const std::string lat = " --latency " + std::to_string(latency_ms);
  REQUIRE(run_jali("stream " + base + ".wav" + lat + " --csv " + rec.string()).exit_code == 0);
  REQUIRE(run_jali("stream " + base + ".wav --phonemes " + base + ".TextGrid" + lat + " --csv " + tg.string()).exit_code == 0);
  const std::string rec_text = jali::test::read_file(rec);
  if (recognized_csv != nullptr) *recognized_csv = rec_text;
  const auto rec_frames = csv_visemes(rec_text), tg_frames = csv_visemes(jali::test::read_file(tg));
  REQUIRE(rec_frames.size() == tg_frames.size());
  const auto truth_frames = truth_at_frame_times(truth, rec_frames.size());
  return {frame_agreement(truth_frames, rec_frames), frame_agreement(truth_frames, tg_frames)};
}

struct Totals {
  EditCounts edits;
  double frames = 0, vis = 0, rhubarb = 0;
  double csv_frames = 0, csv_rec = 0, csv_truth = 0;
  std::vector<double> lags;
};

}  // namespace

TEST_CASE("jali stream without --phonemes: the recognizer's events at their availability, deterministic CSV",
          "[stream][recognizer][corpus]") {
  const jali::test::ScratchDir scratch("stream-recognizer");
  const auto& dir = scratch.path();
  Totals all;
  std::printf("\njali stream AUDIO (recognizer, 256-sample blocks) on the dev corpus; csv-* at --latency %d\n",
              kLatencyMs);
  std::printf("%-24s %4s %6s %6s %7s %6s %6s | %8s %8s\n", "utterance", "ref", "PER", "vis21", "rhubarb", "lag50",
              "lag99", "csv-rec", "csv-tg");
  for (const char* name : kCorpus) {
    INFO(name);
    const std::string base = jali::test::corpus(name);
    const auto csv1 = dir / "a.csv", csv2 = dir / "b.csv", events = dir / "p.jsonl";
    const auto r1 = run_jali("stream " + base + ".wav --csv " + csv1.string() + " --phonemes-out " + events.string());
    INFO(r1.err);
    REQUIRE(r1.exit_code == 0);
    CHECK(r1.err.find("jali stream: recognizer: " + base + ".wav: ") != std::string::npos);
    const auto r2 = run_jali("stream " + base + ".wav --csv " + csv2.string());
    REQUIRE(r2.exit_code == 0);
    const std::string csv = jali::test::read_file(csv1);
    CHECK(csv == jali::test::read_file(csv2));

    // The released events are recognize_clip's, same blocks, same availability.
    const AudioClip clip = read_audio_file(base + ".wav");
    std::vector<TimedPhonemeEvent> timed;
    const AlignedSpeech hyp = recognize_clip(clip, RecognizerConfig{}, 256, &timed);
    const auto lines = read_recognized(events);
    REQUIRE(lines.size() == timed.size());
    std::vector<double> lags;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto spelled = from_arpabet(lines[i].phoneme);
      REQUIRE(spelled);
      CHECK(spelled->items[0].phoneme == timed[i].event.phoneme);
      CHECK(std::abs(lines[i].start - timed[i].event.start.seconds) < 1e-6);
      CHECK(std::abs(lines[i].end - timed[i].event.end.seconds) < 1e-6);
      CHECK(std::abs(lines[i].available - timed[i].available.seconds) < 1e-6);
      lags.push_back(1000.0 * (lines[i].available - lines[i].end));
    }
    CHECK(r1.err.find(std::to_string(timed.size()) + " events") != std::string::npos);

    // Scores of the events (as the recognizer's corpus test) and of the rendered frames.
    const AlignedSpeech truth = read_phoneme_file(base + ".TextGrid");
    const EditCounts e = edit_distance(phone_string(truth), phone_string(hyp));
    const auto& table = VisemeTable::defaults();
    const auto rv = frame_visemes(truth, table, kScoreFrame), hv = frame_visemes(hyp, table, kScoreFrame);
    const auto rr = frame_rhubarb_shapes(truth, kScoreFrame), hr = frame_rhubarb_shapes(hyp, kScoreFrame);
    const double vis = frame_agreement(rv, hv), rhub = frame_agreement(rr, hr);

    std::string rec_csv;
    const auto [csv_rec, csv_tg_score] = csv_scores(base, truth, kLatencyMs, dir, &rec_csv);
    const auto rec_frames = csv_visemes(rec_csv);
    const auto truth_frames = truth_at_frame_times(truth, rec_frames.size());
    // The mouth moves: most frames of the recognized speech are not rest at this look-ahead.
    CHECK(std::count(rec_frames.begin(), rec_frames.end(), kVisemeCount) < static_cast<long>(rec_frames.size()) / 2);

    std::printf("%-24s %4zu %5.1f%% %5.1f%% %6.1f%% %4.0fms %4.0fms | %7.1f%% %7.1f%%\n", name, e.reference,
                100 * e.rate(), 100 * vis, 100 * rhub, quantile(lags, 0.5), quantile(lags, 0.99), 100 * csv_rec,
                100 * csv_tg_score);
    all.edits.substitutions += e.substitutions;
    all.edits.deletions += e.deletions;
    all.edits.insertions += e.insertions;
    all.edits.reference += e.reference;
    all.frames += rv.size();
    all.vis += vis * rv.size();
    all.rhubarb += rhub * rv.size();
    all.csv_frames += truth_frames.size();
    all.csv_rec += csv_rec * truth_frames.size();
    all.csv_truth += csv_tg_score * truth_frames.size();
    all.lags.insert(all.lags.end(), lags.begin(), lags.end());
  }
  std::printf("%-24s %4zu %5.1f%% %5.1f%% %6.1f%% %4.0fms %4.0fms | %7.1f%% %7.1f%%\n", "ALL", all.edits.reference,
              100 * all.edits.rate(), 100 * all.vis / all.frames, 100 * all.rhubarb / all.frames,
              quantile(all.lags, 0.5), quantile(all.lags, 0.99), 100 * all.csv_rec / all.csv_frames,
              100 * all.csv_truth / all.csv_frames);
  // The same sanity floors as the recognizer's own corpus test (far below the measured figures).
  CHECK(all.edits.rate() < 0.75);
  CHECK(all.rhubarb / all.frames > 0.4);
  // The rendered frames keep the recognizer's accuracy: the recognized CSV agrees with the
  // TextGrid at least as well as the recognized phonemes themselves do on 21 visemes, less the
  // rendering's own loss (what the TextGrid-driven CSV misses of a perfect 1.0).
  CHECK(all.csv_rec / all.csv_frames >= all.vis / all.frames - (1.0 - all.csv_truth / all.csv_frames));
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream without --phonemes: frame agreement against the look-ahead", "[stream][recognizer][.sweep]") {
  const jali::test::ScratchDir scratch("stream-recognizer-sweep");
  const auto& dir = scratch.path();
  std::printf("\nframe agreement with the TextGrid (strongest viseme, 21 + rest), whole dev corpus\n");
  std::printf("%8s %10s %10s\n", "latency", "recognized", "textgrid");
  for (int latency : {40, 100, 150, 200, 225, 250, 275, 300, 350, 400, 500, 700, 1000}) {
    double n = 0, rec = 0, tg = 0;
    for (const char* name : kCorpus) {
      const std::string base = jali::test::corpus(name);
      const AlignedSpeech truth = read_phoneme_file(base + ".TextGrid");
      const auto frames = static_cast<double>(std::ceil(truth.duration.seconds * kFps));
      const auto [r, t] = csv_scores(base, truth, latency, dir);
      n += frames;
      rec += r * frames;
      tg += t * frames;
    }
    std::printf("%6d ms %9.1f%% %9.1f%%\n", latency, 100 * rec / n, 100 * tg / n);
  }
  SUCCEED("sweep printed");
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream without --phonemes: --realtime gives the same CSV as as-fast-as-possible", "[stream][recognizer]") {
  const jali::test::ScratchDir scratch("stream-recognizer-rt");
  const auto& dir = scratch.path();
  const std::string base = jali::test::corpus("espeak_bilabial");
  const auto fast = dir / "fast.csv", paced = dir / "paced.csv";
  REQUIRE(run_jali("stream " + base + ".wav --latency 40 --csv " + fast.string()).exit_code == 0);
  const auto r = run_jali("stream " + base + ".wav --latency 40 --realtime --csv " + paced.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string a = jali::test::read_file(fast);
  CHECK(a.size() > 1000);
  CHECK(a == jali::test::read_file(paced));
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream: mixing recognized and given phonemes is refused with a clear error", "[stream][recognizer]") {
  const std::string a = jali::test::corpus("espeak_bilabial"), b = jali::test::corpus("flite_slt_fricative");
  const auto r = run_jali("stream " + a + ".wav " + b + ".wav --phonemes " + a + ".TextGrid");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("mixing recognized and given phonemes is not supported") != std::string::npos);
  const auto out = run_jali("stream " + a + ".wav --phonemes " + a + ".TextGrid --phonemes-out /tmp/x.jsonl");
  CHECK(out.exit_code == 2);
  CHECK(out.err.find("--phonemes-out") != std::string::npos);
  const auto lag = run_jali("stream " + a + ".wav --aligner-lag 50");
  CHECK(lag.exit_code == 2);
  CHECK(lag.err.find("--aligner-lag") != std::string::npos);
}

TEST_CASE("jali stream: several AUDIO without --phonemes, each with its own recognizer", "[stream][recognizer]") {
  const jali::test::ScratchDir scratch("stream-recognizer-multi");
  const auto& dir = scratch.path();
  const std::string a = jali::test::corpus("espeak_bilabial"), b = jali::test::corpus("flite_slt_fricative");
  const auto both = dir / "both.csv", ev = dir / "ev.jsonl", single = dir / "single.csv";
  const auto r = run_jali("stream " + a + ".wav " + b + ".wav --csv " + both.string() + " --phonemes-out " + ev.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("recognizer: " + a + ".wav") != std::string::npos);
  CHECK(r.err.find("recognizer: " + b + ".wav") != std::string::npos);
  // Stream 1 alone gives the same frames as in company: its recognizer is its own.
  REQUIRE(run_jali("stream " + b + ".wav --csv " + single.string()).exit_code == 0);
  CHECK(jali::test::read_file(dir / "both.s1.csv") == jali::test::read_file(single));
  CHECK(std::filesystem::exists(dir / "ev.s0.jsonl"));
  CHECK(std::filesystem::exists(dir / "ev.s1.jsonl"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream --meter adds the terminal meter as one more sink", "[stream][meter]") {
  const std::string base = jali::test::corpus("espeak_bilabial");
  const auto r = run_jali("stream " + base + ".wav --phonemes " + base + ".TextGrid --latency 700 --meter");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  // Not a terminal here: one plain line per 0.5 s of media time, then the summary.
  CHECK(r.err.find("meter: t=0.500") != std::string::npos);
  CHECK(r.err.find("meter: stream 0, 111 frames") != std::string::npos);
}
