// `jali render AUDIO` with no phoneme source: the words are recognized in the audio and aligned,
// then rendered as with a transcript. Every output format, a sensible result (lips close on the
// bilabial-rich "Bob bought my mom a pumpkin pie."), and a clean refusal without the model.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <regex>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::quoted;
using jali::test::run_jali;
namespace fs = std::filesystem;

namespace {


// festival_kal_bilabial: "Bob bought my mom a pumpkin pie." (11 bilabials in the TextGrid).
const std::string kBilabialFile = "festival_kal_bilabial";
constexpr double kBilabialSeconds = 2.78;

}  // namespace

TEST_CASE("render AUDIO alone: every output format from the recognized words", "[render][audio_only]") {
  const jali::test::ScratchDir scratch("audio-only");
  const auto& dir = scratch.path();
  const std::string wav = corpus(kBilabialFile) + ".wav";

  const auto csv = dir / "f.csv";
  auto r = run_jali("render " + wav + " --format csv -o " + quoted(csv));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string csv_text = jali::test::read_file(csv);
  CHECK(csv_text.rfind("t,ja,li,jaw,Ah,Aa,Eh,Ee,Ih,Schwa,Oh,U,Oo,Uh,Eu,R,W,JY,ShChZh,SZ,Th,FV,MBP,LNTD,GK\n",
                       0) == 0);
  const long rows = std::count(csv_text.begin(), csv_text.end(), '\n') - 1;
  CHECK(std::abs(rows - static_cast<long>(std::ceil(kBilabialSeconds * 60))) <= 1);

  const auto tsv = dir / "f.tsv";
  r = run_jali("render " + wav + " --format tsv -o " + quoted(tsv));
  REQUIRE(r.exit_code == 0);
  std::string tsv_text = jali::test::read_file(tsv);
  std::replace(tsv_text.begin(), tsv_text.end(), '\t', ',');
  CHECK(tsv_text == csv_text);  // recognition is deterministic: the same frames

  const auto json = dir / "f.json";
  r = run_jali("render " + wav + " --frames -o " + quoted(json));
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(jali::test::read_file(json));
  CHECK(doc.at("format") == "jali-rt render");
  CHECK(doc.at("summary").at("phonemes").get<int>() >= 15);  // the sentence has 21 and pauses
  CHECK(doc.at("summary").at("words").get<int>() >= 1);
  CHECK(doc.at("articulations").size() >= 10);
  CHECK(doc.at("frames").at("t").size() == static_cast<std::size_t>(rows));

  const auto mel = dir / "f.mel";
  r = run_jali("render " + wav + " --format mel --mel-node face -o " + quoted(mel));
  REQUIRE(r.exit_code == 0);
  CHECK(jali::test::read_file(mel).find("setKeyframe") != std::string::npos);

  // Stdout by default, like the other phoneme sources.
  r = run_jali("render " + wav + " --format csv");
  REQUIRE(r.exit_code == 0);
  CHECK(r.out == csv_text);
}

TEST_CASE("render AUDIO alone: the lips close on the bilabials it hears", "[render][audio_only]") {
  const auto r = run_jali("render " + corpus(kBilabialFile) + ".wav --audit --summary");
  INFO(r.err << r.out);
  REQUIRE(r.exit_code == 0);
  const std::regex row(R"(constraint 1: bilabials close the lips\s+(\d+) / (\d+))");
  std::smatch m;
  REQUIRE(std::regex_search(r.out, m, row));
  const int held = std::stoi(m[1]), checked = std::stoi(m[2]);
  CHECK(checked >= 8);  // of the 11 the text has: recognition finds most of them
  CHECK(held == checked);
  CHECK(r.err.find("warning") == std::string::npos);
}

TEST_CASE("render AUDIO alone without the speech model: one clear error line",
          "[render][audio_only][errors]") {
  const jali::test::ScratchDir scratch("no-model");
  const auto& dir = scratch.path();
  const auto out = dir / "out.json";
  const auto r = run_jali("render " + corpus(kBilabialFile) + ".wav --speech-model " + quoted(dir / "none") +
                          " -o " + quoted(out));
  INFO(r.err);
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("speech model: acoustic model directory not found") != std::string::npos);
  CHECK(r.err.find((dir / "none").string()) != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(out));

  // The acoustic model is there but the word model is not.
  fs::create_directories(dir / "partial");
  fs::create_symlink("/usr/share/pocketsphinx/model/en-us/en-us", dir / "partial" / "en-us");
  fs::create_symlink("/usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin",
                     dir / "partial" / "en-us-phone.lm.bin");
  const auto p = run_jali("render " + corpus(kBilabialFile) + ".wav --speech-model " +
                          quoted(dir / "partial") + " -o " + quoted(out));
  INFO(p.err);
  CHECK(p.exit_code != 0);
  CHECK(p.err.find("word language model not found") != std::string::npos);
  CHECK(std::count(p.err.begin(), p.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(out));

  const auto both = run_jali("render " + corpus(kBilabialFile) + ".wav --phonemes " + corpus(kBilabialFile) +
                             ".TextGrid --speech-model " + quoted(dir));
  CHECK(both.exit_code != 0);  // a phoneme file needs no speech model
}
