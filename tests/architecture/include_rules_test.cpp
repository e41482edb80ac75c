// The architecture, checked: every include line of the project against cmake/include_rules.txt.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "architecture/include_rules.h"
#include "support/scratch_dir.h"

namespace fs = std::filesystem;
using jali::test::arrow_loops;
using jali::test::include_violations;
using jali::test::read_include_rules;

namespace {
const fs::path kRoot = JALI_SOURCE_DIR;

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}
}  // namespace

TEST_CASE("every include of the project follows the architecture's arrows", "[architecture]") {
  const auto rules = read_include_rules(kRoot / "cmake/include_rules.txt");
  REQUIRE(rules.may_include.size() >= 14);
  const auto violations = include_violations(kRoot, rules);
  for (const auto& v : violations) UNSCOPED_INFO(v);
  CHECK(violations.empty());
}

TEST_CASE("the architecture's arrows close no loop between folders", "[architecture]") {
  const auto rules = read_include_rules(kRoot / "cmake/include_rules.txt");
  const auto loops = arrow_loops(rules);
  for (const auto& l : loops) UNSCOPED_INFO(l);
  CHECK(loops.empty());
  // The pure layers and the wire (net) stay below the runtime and the tools.
  for (const std::string pure : {"analysis", "coarticulation", "coarticulation/vocabulary", "net"})
    for (const auto& to : rules.may_include.at(pure)) {
      CHECK(to.rfind("runtime", 0) != 0);
      CHECK(to.rfind("tools", 0) != 0);
    }
  CHECK(rules.may_include.at("runtime/rt") == std::set<std::string>{"coarticulation/vocabulary"});
}

TEST_CASE("a forbidden include or a loop in the table is reported", "[architecture]") {
  const jali::test::ScratchDir dir("include-rules");
  const fs::path root = dir.path();
  write(root / "cmake/include_rules.txt",
        "lower:\nupper: lower\n# a comment\nupper/inner: upper lower\n");
  write(root / "lower/a.h", "#pragma once\n#include <vector>\n#include \"b.h\"\n");
  write(root / "upper/c.cpp", "#include \"lower/a.h\"\n#include \"upper/d.h\"\n");
  write(root / "upper/inner/e.cpp", "#include \"upper/c.h\"\n");
  auto rules = read_include_rules(root / "cmake/include_rules.txt");
  CHECK(include_violations(root, rules).empty());
  CHECK(arrow_loops(rules).empty());

  write(root / "lower/f.cpp", "#include \"lower/a.h\"\n  #  include \"upper/inner/g.h\"\n");
  const auto violations = include_violations(root, rules);
  REQUIRE(violations.size() == 1);
  CHECK(violations[0] == "lower/f.cpp:2: includes upper/inner/g.h (lower -> upper/inner is not an arrow)");

  rules.may_include["lower"].insert("upper/inner");
  const auto loops = arrow_loops(rules);
  REQUIRE_FALSE(loops.empty());
  CHECK(loops[0].find("lower -> upper/inner -> ") == 0);
}

TEST_CASE("a malformed rules line names its file and line", "[architecture]") {
  const jali::test::ScratchDir dir("include-rules-bad");
  write(dir.path() / "rules.txt", "lower:\nupper lower\n");
  CHECK_THROWS_WITH(read_include_rules(dir.path() / "rules.txt"),
                    Catch::Contains("rules.txt:2: expected 'folder: folders...'"));
}
