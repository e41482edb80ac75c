// `jali stream --phonemes-out` (recognized phonemes as JSON lines) goes through the staged
// writer like every output (docs/render.md, nothing half-written): the finished file alone on
// success; on failure one error line naming the file and nothing left behind.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::run_jali;
namespace fs = std::filesystem;

namespace {
std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}));
}
}  // namespace

TEST_CASE("stream --phonemes-out: the whole file or nothing", "[stream][recognizer][phonemes-out]") {
  const jali::test::ScratchDir scratch("phonemes-out");
  const auto& dir = scratch.path();
  const std::string audio = corpus("espeak_bilabial.wav");

  const auto events = dir / "events.jsonl";
  const auto ok = run_jali("stream " + audio + " --phonemes-out '" + events.string() + "'");
  INFO(ok.err);
  REQUIRE(ok.exit_code == 0);
  CHECK(entries(dir) == 1);
  const std::string text = jali::test::read_file(events);
  REQUIRE_FALSE(text.empty());
  CHECK(text.back() == '\n');
  CHECK(text.find("\"available\":") != std::string::npos);
  // It reads back as a phoneme file.
  const auto back = run_jali("render " + audio + " --phonemes '" + events.string() + "' --format csv");
  INFO(back.err);
  CHECK(back.exit_code == 0);

  // A folder that does not exist: nothing is created.
  const auto missing = dir / "no-such-folder" / "events.jsonl";
  const auto r1 = run_jali("stream " + audio + " --phonemes-out '" + missing.string() + "'");
  CHECK(r1.exit_code != 0);
  CHECK(r1.err.find(missing.string()) != std::string::npos);
  CHECK(std::count(r1.err.begin(), r1.err.end(), '\n') == 1);
  // A target that cannot be replaced (a folder of that name): the staged text is removed.
  const auto blocked = dir / "blocked.jsonl";
  fs::create_directory(blocked);
  const auto r2 = run_jali("stream " + audio + " --phonemes-out '" + blocked.string() + "'");
  INFO(r2.err);
  CHECK(r2.exit_code != 0);
  CHECK(r2.err.find(blocked.string()) != std::string::npos);
  CHECK(fs::is_directory(blocked));
  CHECK(entries(dir) == 2);  // events.jsonl and the folder, no staged file
  fs::remove_all(dir);
}
