// `jali render --format tsv` (docs/render.md): the CSV's columns and header, tab-separated, written
// through the same staged writer (runtime/export/output_file.h) as every other format.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::run_jali;
namespace fs = std::filesystem;

TEST_CASE("render --format tsv: the CSV's header and values, tab-separated", "[render][formats][tsv]") {
  const jali::test::ScratchDir scratch("render-tsv");
  const auto& dir = scratch.path();
  const std::string base = corpus("espeak_bilabial");
  const std::string args = "render " + base + ".wav --phonemes " + base + ".TextGrid --fps 30 ";
  const auto csv = run_jali(args + "--format csv");
  REQUIRE(csv.exit_code == 0);
  const auto out = dir / "frames.tsv";
  const auto tsv = run_jali(args + "--format tsv -o '" + out.string() + "'");
  INFO(tsv.err);
  REQUIRE(tsv.exit_code == 0);
  CHECK(tsv.out.empty());
  const std::string text = jali::test::read_file(out);
  CHECK(text.substr(0, text.find('\n')) ==
        "t\tja\tli\tjaw\tAh\tAa\tEh\tEe\tIh\tSchwa\tOh\tU\tOo\tUh\tEu\tR\tW\tJY\tShChZh\tSZ\tTh\tFV\tMBP\tLNTD\tGK");
  CHECK(text.find(',') == std::string::npos);
  std::string as_csv = text;
  std::replace(as_csv.begin(), as_csv.end(), '\t', ',');
  CHECK(as_csv == csv.out);  // same rows, same numbers
  CHECK(std::count(text.begin(), text.end(), '\n') == 1 + 56);  // header + 1.849 s at 30 fps

  // The staged writer: nothing but the finished file is left beside it...
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1);
  // ...and a failed run writes nothing at all.
  const auto bad = dir / "never.tsv";
  const auto r = run_jali("render " + base + ".wav --phonemes " + dir.string() + "/missing.TextGrid --format tsv -o '" +
                          bad.string() + "'");
  CHECK(r.exit_code != 0);
  CHECK_FALSE(fs::exists(bad));
  CHECK_FALSE(jali::test::staged_temporary_left(bad));
  fs::remove_all(dir);
}

TEST_CASE("docs/render.md states the CSV header the code writes", "[render][formats][docs]") {
  const std::string base = corpus("espeak_bilabial");
  const auto csv = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid --format csv");
  REQUIRE(csv.exit_code == 0);
  const std::string header = csv.out.substr(0, csv.out.find('\n'));
  const std::string doc = jali::test::read_file(jali::test::source_file("docs/render.md"));
  CHECK(doc.find("    " + header + "\n") != std::string::npos);
  CHECK(doc.find("Why `jaw` is there") != std::string::npos);
}
