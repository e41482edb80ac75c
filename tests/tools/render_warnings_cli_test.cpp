// `jali render` says on stderr, one line each, when the phonemes do not fit the audio: a
// transcript of other speech (far too long or short for the sound, or a poor alignment score),
// phonemes that end long before the audio does, speech phonemes over silence. Sources that fit
// raise none of them.
#include <catch2/catch.hpp>

#include <filesystem>

#include <sndfile.h>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::quoted;
using jali::test::run_jali;
namespace fs = std::filesystem;

namespace {

long warning_lines(const std::string& err) {
  long n = 0;
  for (std::size_t at = err.find("warning:"); at != std::string::npos; at = err.find("warning:", at + 1)) ++n;
  return n;
}

// `wav` played `times` times in a row, as one file at its rate.
void write_repeated(const fs::path& out, const std::string& wav, int times) {
  SF_INFO in_info{};
  SNDFILE* in = sf_open(wav.c_str(), SFM_READ, &in_info);
  REQUIRE(in != nullptr);
  std::vector<float> x(static_cast<std::size_t>(in_info.frames * in_info.channels));
  sf_readf_float(in, x.data(), in_info.frames);
  sf_close(in);
  SF_INFO out_info{};
  out_info.samplerate = in_info.samplerate;
  out_info.channels = in_info.channels;
  out_info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* o = sf_open(out.c_str(), SFM_WRITE, &out_info);
  REQUIRE(o != nullptr);
  for (int i = 0; i < times; ++i) sf_writef_float(o, x.data(), in_info.frames);
  sf_close(o);
}

}  // namespace

TEST_CASE("render warnings: none for phonemes and transcripts that belong to the audio",
          "[render][warnings]") {
  for (const std::string& u : jali::test::corpus_names()) {
    const std::string base = corpus(u);
    const auto tg = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid -o /dev/null");
    INFO(u << " TextGrid: " << tg.err);
    CHECK(tg.exit_code == 0);
    CHECK(tg.err.empty());
    const auto tr = run_jali("render " + base + ".wav --transcript " + base + ".txt -o /dev/null");
    INFO(u << " transcript: " << tr.err);
    CHECK(tr.exit_code == 0);
    CHECK(tr.err.empty());
    // -o /dev/null writes to the device; it must never replace it with a file.
    CHECK(std::filesystem::is_character_file("/dev/null"));
  }
}

TEST_CASE("render warnings: a transcript that does not fit the audio", "[render][warnings]") {
  // "Front left." (0.7 s of sound) given a 21-phoneme sentence: far too long.
  auto r = run_jali("render " + corpus("human_alsa_front_left") + ".wav --transcript " +
                    corpus("flite_slt_fricative") + ".txt -o /dev/null");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("jali render: warning: the transcript is far too long for the audio") !=
        std::string::npos);

  // A 25-phoneme utterance given "Front left.": far too short.
  r = run_jali("render " + corpus("human_librivox_0880") + ".wav --transcript " +
               corpus("human_alsa_front_left") + ".txt -o /dev/null");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("jali render: warning: the transcript is far too short for the audio") !=
        std::string::npos);

  // Another sentence of about the right length: the alignment score gives it away.
  r = run_jali("render " + corpus("flite_slt_fricative") + ".wav --transcript " +
               corpus("festival_slt_question") + ".txt -o /dev/null");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("jali render: warning: the transcript fits the audio poorly") != std::string::npos);
  CHECK(warning_lines(r.err) == std::count(r.err.begin(), r.err.end(), '\n'));  // one line each
}

TEST_CASE("render warnings: phonemes that end long before the audio does", "[render][warnings]") {
  const jali::test::ScratchDir scratch("early-end");
  const auto& dir = scratch.path();
  const auto twice = dir / "twice.wav";
  write_repeated(twice, corpus("espeak_bilabial") + ".wav", 2);  // the sentence, said twice
  const auto r = run_jali("render " + quoted(twice) + " --phonemes " + corpus("espeak_bilabial") +
                          ".TextGrid -o /dev/null");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("jali render: warning: the phonemes end at 1.") != std::string::npos);
  CHECK(r.err.find("do they belong to this audio?") != std::string::npos);
  CHECK(warning_lines(r.err) == 1);
}

TEST_CASE("render warnings: speech phonemes over silence", "[render][warnings]") {
  const jali::test::ScratchDir scratch("over-silence");
  const auto& dir = scratch.path();
  const auto quiet = dir / "quiet.wav";
  jali::test::write_noise_wav(quiet, 1.85);  // a noise floor, no speech
  auto r = run_jali("render " + quoted(quiet) + " --phonemes " + corpus("espeak_bilabial") +
                    ".TextGrid -o /dev/null");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("of speech phonemes lie over silence") != std::string::npos);
  CHECK(r.err.find("words over silence: 'bob' 'bought'") != std::string::npos);

  r = run_jali("render " + quoted(quiet) + " --text 'Bob bought my mom a pumpkin pie.' -o /dev/null");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("of speech phonemes lie over silence") != std::string::npos);
  CHECK(warning_lines(r.err) == std::count(r.err.begin(), r.err.end(), '\n'));
}
