// `jali analyze` end to end (runs the built CLI, JALI_BINARY): output format, the band
// header, WAV variants (8-bit, float, stereo down-mix, NaN samples, one sample) and errors
// that leave nothing half-written.
#include <catch2/catch.hpp>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "support/corpus_readers.h"
#include "support/files.h"
#include "support/jali_command.h"
#include "support/scratch_dir.h"
#include "support/test_data.h"

namespace {

namespace fs = std::filesystem;
using jali::test::read_file;
using jali::test::run_jali;

struct Row {
  double t, f0, db, hf;
};

std::vector<Row> rows(const std::string& tsv) {
  std::vector<Row> r;
  std::istringstream in(tsv);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      CHECK(line == "t\tf0\tintensity_db\thf_intensity_db");
      header = true;
      continue;
    }
    Row x{};
    std::istringstream ls(line);
    ls >> x.t >> x.f0 >> x.db >> x.hf;
    r.push_back(x);
  }
  return r;
}

void write_wav(const fs::path& p, const std::vector<float>& interleaved, int rate, int channels, int format) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | format;
  SNDFILE* f = sf_open(p.string().c_str(), SFM_WRITE, &info);
  REQUIRE(f != nullptr);
  sf_command(f, SFC_SET_CLIPPING, nullptr, SF_TRUE);
  sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size() / channels));
  sf_close(f);
}

const std::string kCorpus = jali::test::corpus_dir() + "/";

}  // namespace

TEST_CASE("jali analyze writes the tsv contract", "[analysis][cli]") {
  const jali::test::ScratchDir scratch("analyze-tsv");
  const fs::path& d = scratch.path();
  const fs::path out = d / "a.tsv";
  REQUIRE(run_jali("analyze " + kCorpus + "human_alsa_front_left.wav -o " + out.string()).exit_code == 0);
  const std::string text = read_file(out);
  CHECK(text.find("# hf band: 8000.0 - 20000.0 Hz") != std::string::npos);
  const auto r = rows(text);
  const auto ref = jali::test::read_praat_tsv(kCorpus + "human_alsa_front_left.praat.tsv");
  REQUIRE(r.size() == ref.size());
  for (std::size_t i = 0; i < r.size(); ++i) CHECK(r[i].t == Approx(0.01 * i).margin(1e-9));

  REQUIRE(run_jali("analyze " + kCorpus + "espeak_bilabial.wav --step 0.005 --format json -o " +
                   (d / "a.json").string())
              .exit_code == 0);
  const std::string json = read_file(d / "a.json");
  CHECK(json.find("\"hf_band_hz\"") != std::string::npos);
  CHECK(json.find("\"frames\"") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("jali analyze reads 8-bit, float and stereo WAVs and says when it down-mixes", "[analysis][cli]") {
  const jali::test::ScratchDir scratch("analyze-variants");
  const fs::path& d = scratch.path();
  const auto a = jali::test::read_corpus_wav("festival_slt_question");
  REQUIRE(run_jali("analyze " + kCorpus + "festival_slt_question.wav -o " + (d / "ref.tsv").string()).exit_code == 0);
  const auto ref = rows(read_file(d / "ref.tsv"));

  std::vector<float> stereo;
  for (float v : a.samples) {
    stereo.push_back(v);
    stereo.push_back(v);
  }
  write_wav(d / "u8.wav", a.samples, a.sample_rate, 1, SF_FORMAT_PCM_U8);
  write_wav(d / "f32.wav", a.samples, a.sample_rate, 1, SF_FORMAT_FLOAT);
  write_wav(d / "stereo.wav", stereo, a.sample_rate, 2, SF_FORMAT_PCM_16);
  for (const char* name : {"u8", "f32", "stereo"}) {
    INFO(name);
    const fs::path tsv = d / (std::string(name) + ".tsv");
    const auto run = run_jali("analyze " + (d / (std::string(name) + ".wav")).string() + " -o " + tsv.string());
    REQUIRE(run.exit_code == 0);
    const std::string text = read_file(tsv);
    const auto r = rows(text);
    REQUIRE(r.size() == ref.size());
    int agree = 0;
    double diff = 0.0;
    int loud = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      agree += (r[i].f0 > 0) == (ref[i].f0 > 0);
      if (ref[i].db > 50.0) {
        diff += std::fabs(r[i].db - ref[i].db);
        ++loud;
      }
    }
    if (std::string(name) == "u8") {
      CHECK(agree >= 0.9 * r.size());  // 8-bit: quantisation noise, a few voicing edges move
      CHECK(diff / loud < 1.0);
    } else {
      CHECK(agree == static_cast<int>(r.size()));
      CHECK(diff / loud < 0.01);
    }
    if (std::string(name) == "stereo") {
      CHECK(text.find("2 channels, down-mixed to mono") != std::string::npos);
      CHECK(run.err.find("down-mixed") != std::string::npos);
    }
  }
  fs::remove_all(d);
}

TEST_CASE("jali analyze counts NaN samples and handles a one-sample file", "[analysis][cli]") {
  const jali::test::ScratchDir scratch("analyze-nan");
  const fs::path& d = scratch.path();
  auto a = jali::test::read_corpus_wav("flite_slt_fricative");
  for (std::size_t i = 500; i < a.samples.size(); i += 1000) a.samples[i] = std::numeric_limits<float>::quiet_NaN();
  write_wav(d / "nan.wav", a.samples, a.sample_rate, 1, SF_FORMAT_FLOAT);
  const auto nan_run = run_jali("analyze " + (d / "nan.wav").string() + " -o " + (d / "nan.tsv").string());
  REQUIRE(nan_run.exit_code == 0);
  const std::size_t expected = (a.samples.size() - 500 + 999) / 1000;
  CHECK(read_file(d / "nan.tsv").find("# nonfinite samples (analysed as 0): " + std::to_string(expected)) !=
        std::string::npos);
  CHECK(nan_run.err.find("NaN/Inf") != std::string::npos);
  for (const auto& r : rows(read_file(d / "nan.tsv"))) {
    CHECK(std::isfinite(r.db));
    CHECK(std::isfinite(r.f0));
  }

  write_wav(d / "one.wav", {0.25f}, 16000, 1, SF_FORMAT_PCM_16);
  REQUIRE(run_jali("analyze " + (d / "one.wav").string() + " -o " + (d / "one.tsv").string()).exit_code == 0);
  CHECK(rows(read_file(d / "one.tsv")).size() == 1);
  fs::remove_all(d);
}

TEST_CASE("jali analyze errors name the file and leave the output untouched", "[analysis][cli]") {
  const jali::test::ScratchDir scratch("analyze-errors");
  const fs::path& d = scratch.path();
  const fs::path out = d / "keep.tsv";
  {
    std::ofstream(out) << "previous content\n";
  }
  const auto missing = run_jali("analyze " + (d / "missing.wav").string() + " -o " + out.string());
  CHECK(missing.exit_code != 0);
  CHECK(missing.err.find("missing.wav") != std::string::npos);
  const auto bad_step = run_jali("analyze " + kCorpus + "espeak_bilabial.wav --step 0.5 -o " + out.string());
  CHECK(bad_step.exit_code != 0);
  CHECK(bad_step.err.find("step") != std::string::npos);
  {
    std::ofstream(d / "not_audio.wav") << "this is not a WAV file\n";
  }
  CHECK(run_jali("analyze " + (d / "not_audio.wav").string() + " -o " + out.string()).exit_code != 0);
  CHECK(read_file(out) == "previous content\n");
  for (const auto& e : fs::directory_iterator(d)) CHECK(e.path().string().find(".part") == std::string::npos);
  fs::remove_all(d);
}

// analyze writes through jali::write_output, as render, stream and say do: the same staging,
// the same one-line errors naming the file.
TEST_CASE("jali analyze: an output it cannot write is one error line naming it, nothing left behind",
          "[analysis][cli]") {
  const jali::test::ScratchDir scratch("analyze-unwritable");
  const fs::path& d = scratch.path();
  const std::string audio = kCorpus + "espeak_bilabial.wav";
  const fs::path nowhere = d / "no_such_dir" / "out.tsv";
  const fs::path a_dir = d / "a_dir";  // a directory where the file should go
  fs::create_directories(a_dir);
  struct Case {
    fs::path out;
    std::string says;
  };
  for (const Case& c : {Case{nowhere, "cannot create output file: No such file or directory"},
                        Case{a_dir, "cannot move output into place: Is a directory"}}) {
    const auto run = run_jali("analyze " + audio + " -o " + c.out.string());
    CHECK(run.exit_code != 0);
    const std::string& err = run.err;
    INFO(err);
    CHECK(err.find(c.out.string() + ": " + c.says) != std::string::npos);
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  }
  CHECK(fs::is_directory(a_dir));
  CHECK(fs::is_empty(a_dir));
  for (const auto& e : fs::directory_iterator(d))
    CHECK((e.path().filename() == "a_dir" || e.path().filename() == "err"));
  fs::remove_all(d);
}
