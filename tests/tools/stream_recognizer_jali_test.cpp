// `jali stream AUDIO` without --phonemes: the recognized phonemes carry no words and no lexical
// stress, yet JA and LI must follow the voice's loudness and pitch as they do with aligned
// phonemes. A quiet-then-loud recording, at the default look-ahead and at --latency 60, must show
// at least 0.1 more mean JA and mean LI over its loud part than over its quiet part:
//  - tests/data/jali_quiet_loud: one sentence quiet and flat, then loud and emphatic;
//  - a corpus utterance at -20 dB, then the same at full level (loudness alone).
#include <catch2/catch.hpp>

#include <sndfile.h>

#include <cstdio>
#include <sstream>

#include "support/corpus_readers.h"
#include "tools/cli_support.h"

using jali::test::run_jali;

namespace {

struct Means {
  double ja = 0, li = 0;
  int frames = 0;
};

// Mean JA and LI of the CSV's frames before and from `split` seconds.
std::pair<Means, Means> halves(const std::string& csv, double split) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header: t,ja,li,...
  Means quiet, loud;
  while (std::getline(in, line)) {
    double t = 0, ja = 0, li = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &ja, &li) != 3) continue;
    Means& m = t < split ? quiet : loud;
    m.ja += ja;
    m.li += li;
    ++m.frames;
  }
  for (Means* m : {&quiet, &loud}) {
    m->ja /= std::max(1, m->frames);
    m->li /= std::max(1, m->frames);
  }
  return {quiet, loud};
}

void check_louder_part(const std::string& wav, double split, const std::filesystem::path& dir) {
  for (const char* latency : {"", " --latency 60"}) {
    const auto csv = dir / "out.csv";
    const auto r = run_jali("stream '" + wav + "'" + latency + " --csv '" + csv.string() + "'");
    REQUIRE(r.exit_code == 0);
    const auto [quiet, loud] = halves(jali::test::read_file(csv), split);
    std::printf("%s%s: quiet JA %.3f LI %.3f, loud JA %.3f LI %.3f\n",
                std::filesystem::path(wav).filename().c_str(), latency, quiet.ja, quiet.li, loud.ja, loud.li);
    REQUIRE(quiet.frames > 100);
    REQUIRE(loud.frames > 100);
    CHECK(loud.ja - quiet.ja >= 0.1);
    CHECK(loud.li - quiet.li >= 0.1);
  }
}

}  // namespace

TEST_CASE("jali stream, recognized phonemes: JA/LI higher over the loud half of quiet_then_loud",
          "[stream][recognizer][jali]") {
  const jali::test::ScratchDir scratch("stream-rec-jali");
  const auto& dir = scratch.path();
  // The quiet utterance is the file's first 93228 samples at 22.05 kHz (its README).
  check_louder_part(jali::test::test_data("jali_quiet_loud/quiet_then_loud.wav"), 4.228027, dir);
  std::filesystem::remove_all(dir);
}

TEST_CASE(
    "jali stream, recognized phonemes: JA/LI follow loudness alone (an utterance at -20 dB, then at full "
    "level)",
    "[stream][recognizer][jali]") {
  const jali::test::ScratchDir scratch("stream-rec-jali-level");
  const auto& dir = scratch.path();
  const auto audio = jali::test::read_corpus_wav("human_librivox_0880");
  REQUIRE(audio.channels == 1);
  const std::vector<float>& speech = audio.samples;

  // 0.5 s silence, the utterance at 0.1 x, 0.5 s silence | the utterance at full level, 0.5 s.
  const std::size_t pad = static_cast<std::size_t>(audio.sample_rate / 2);
  std::vector<float> x(pad, 0.0f);
  for (float v : speech) x.push_back(0.1f * v);
  x.insert(x.end(), pad, 0.0f);
  const double split = static_cast<double>(x.size()) / audio.sample_rate;
  x.insert(x.end(), speech.begin(), speech.end());
  x.insert(x.end(), pad, 0.0f);
  const auto wav = dir / "quiet_then_loud_level.wav";
  SF_INFO out_info{};
  out_info.samplerate = audio.sample_rate;
  out_info.channels = 1;
  out_info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* out = sf_open(wav.c_str(), SFM_WRITE, &out_info);
  REQUIRE(out != nullptr);
  sf_write_float(out, x.data(), static_cast<sf_count_t>(x.size()));
  sf_close(out);

  check_louder_part(wav.string(), split, dir);
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream --phonemes-out keeps 'stress unknown': rendered from the file, JA/LI still follow the voice",
          "[stream][recognizer][jali][phonemes-out]") {
  const jali::test::ScratchDir scratch("stream-rec-jali-file");
  const auto& dir = scratch.path();
  const std::string wav = jali::test::test_data("jali_quiet_loud/quiet_then_loud.wav");
  const auto events = dir / "events.jsonl", live = dir / "live.csv", again = dir / "again.csv";
  const auto r1 = run_jali("stream '" + wav + "' --csv '" + live.string() + "' --phonemes-out '" + events.string() + "'");
  REQUIRE(r1.exit_code == 0);
  const std::string lines = jali::test::read_file(events);
  CHECK(lines.find("\"stress_known\":false") != std::string::npos);
  // The file read back as the phoneme source of an offline render: JA/LI rise with the voice as
  // they do with the recognizer itself (a file that said nothing of stress gave flat JA/LI).
  const auto r2 = run_jali("render '" + wav + "' --phonemes '" + events.string() + "' --format csv -o '" +
                           again.string() + "'");
  INFO(r2.err);
  REQUIRE(r2.exit_code == 0);
  const auto [quiet, loud] = halves(jali::test::read_file(again), 4.228027);
  std::printf("quiet_then_loud.wav, recognized events read back: quiet JA %.3f LI %.3f, loud JA %.3f LI %.3f\n",
              quiet.ja, quiet.li, loud.ja, loud.li);
  CHECK(loud.ja - quiet.ja >= 0.1);
  CHECK(loud.li - quiet.li >= 0.1);
}
