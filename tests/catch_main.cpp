// Catch2 v2 entry point, compiled once for every suite.
//
// Each ctest entry runs its suite with the test case's name as the test spec (tests/CMakeLists.txt,
// catch_discover_tests). Two guards keep an entry from passing without running its test:
// - a run whose test spec matches no test case fails (exit 2), as with `--warn NoTests` (set here:
//   Catch 2.13 takes one --warn on its command line, and the entries pass --warn NoAssertions);
// - a run fails, naming the test case, when some test case name does not survive discovery: a ';'
//   (catch_discover_tests keeps the names in a CMake list and splits there) or a spec, built from
//   the name as catch_discover_tests builds it, that does not select exactly that test case (a
//   '\' is read as an escape, a leading '~' excludes the test and runs all the others, ...).
//   Listing runs (discovery) are left alone so that the entries exist and fail. (A name starting
//   with '-' needs no check: its entry fails, Catch reading the name as an unknown option.)
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <iostream>
#include <string>

namespace {

// The test spec catch_discover_tests (CatchAddTests.cmake) gives the entry of a test case named
// `name`: the line --list-test-names-only prints (quoted when it starts with '#'), with ',', '['
// and ']' escaped.
std::string discovered_spec(const std::string& name) {
  const std::string listed = name.rfind('#', 0) == 0 ? '"' + name + '"' : name;
  std::string spec;
  for (const char c : listed) {
    if (c == ',' || c == '[' || c == ']') spec += '\\';
    spec += c;
  }
  return spec;
}

// The names of test cases whose ctest entry would not run exactly them, reported on stderr.
int unaddressable_test_cases(Catch::Session& session) {
  const auto& config = session.config();
  const auto& all = Catch::getAllTestCasesSorted(config);
  int bad = 0;
  for (const auto& test : all) {
    const std::string& name = test.getTestCaseInfo().name;
    bool ok = name.find(';') == std::string::npos;
    if (ok) {
      const auto spec = Catch::TestSpecParser(Catch::ITagAliasRegistry::get()).parse(discovered_spec(name)).testSpec();
      const auto matched = Catch::filterTests(all, spec, config);
      ok = matched.size() == 1 && matched.front().getTestCaseInfo().name == name;
    }
    if (!ok) {
      ++bad;
      std::cerr << "test case name that its ctest entry cannot select (rename it: no ';' or '\\', "
                   "no leading '~' or wildcard): \""
                << name << "\" at " << test.getTestCaseInfo().lineInfo << '\n';
    }
  }
  return bad;
}

}  // namespace

int main(int argc, char* argv[]) {
  Catch::Session session;
  if (const int rc = session.applyCommandLine(argc, argv); rc != 0) return rc;
  auto& data = session.configData();
  data.warnings = static_cast<Catch::WarnAbout::What>(data.warnings | Catch::WarnAbout::NoTests);
  const bool listing = data.listTests || data.listTestNamesOnly || data.listTags || data.listReporters;
  if (!listing && !data.showHelp && !data.libIdentify && unaddressable_test_cases(session) > 0) return 2;
  return session.run();
}
