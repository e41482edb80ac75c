// `jali say --no-play --wav / --csv / --phonemes-out`: every file goes through the staged
// writer (runtime/formats/staged_file.h). On success the finished files alone, the WAV and the
// JSON lines readable by `jali render`; when a target cannot be replaced, one error line, exit
// code 2, no temporary left and the target as it was.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tools/cli_support.h"

using jali::test::run_jali;
namespace fs = std::filesystem;

TEST_CASE("say --no-play: WAV, CSV and phonemes written whole, read back by render", "[say][staged]") {
  const jali::test::ScratchDir scratch("say-outputs");
  const auto& dir = scratch.path();
  const auto wav = dir / "say.wav", csv = dir / "say.csv", phonemes = dir / "say.jsonl";
  const auto r = run_jali("say 'Peter Piper picked a peck.' --no-play --wav '" + wav.string() + "' --csv '" +
                          csv.string() + "' --phonemes-out '" + phonemes.string() + "'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("jali say: 1 utterance(s)") != std::string::npos);
  for (const auto& f : {wav, csv, phonemes}) {
    CHECK(fs::file_size(f) > 0);
    CHECK_FALSE(jali::test::staged_temporary_left(f));
  }
  const auto back =
      run_jali("render '" + wav.string() + "' --phonemes '" + phonemes.string() + "' --format csv");
  INFO(back.err);
  CHECK(back.exit_code == 0);
  CHECK(back.out.rfind("t,ja,li,jaw,", 0) == 0);
  fs::remove_all(dir);
}

TEST_CASE("say --wav onto a target it cannot replace: an error, no temporary, no half file",
          "[say][staged]") {
  const jali::test::ScratchDir scratch("say-wav-blocked");
  const auto& dir = scratch.path();
  const auto wav = dir / "say.wav";
  fs::create_directories(wav / "occupied");  // rename() cannot put a file over a non-empty folder
  const auto r = run_jali("say 'Hello.' --no-play --wav '" + wav.string() + "'");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("jali say: error: " + wav.string() + ": cannot move output into place") !=
        std::string::npos);
  CHECK_FALSE(jali::test::staged_temporary_left(wav));
  CHECK(fs::is_directory(wav / "occupied"));
  fs::remove_all(dir);
}
