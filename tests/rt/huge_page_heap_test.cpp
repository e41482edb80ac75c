// The heap's huge-page switch: reading glibc.malloc.hugetlb from GLIBC_TUNABLES.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "runtime/rt/huge_page_heap.h"
#include "support/scoped_env.h"

namespace {

bool reads(const char* tunables) {
  jali::test::ScopedEnv t("GLIBC_TUNABLES", tunables);
  return jali::rt::heap_uses_huge_pages();
}

}  // namespace

TEST_CASE("huge page heap: glibc.malloc.hugetlb is read wherever it stands in GLIBC_TUNABLES") {
  constexpr bool on = jali::rt::kHugePageHeapSupported;
  CHECK(reads("glibc.malloc.hugetlb=1") == on);
  CHECK(reads("glibc.malloc.hugetlb=2") == on);  // hugetlbfs pages: also huge
  CHECK(reads("glibc.malloc.check=3:glibc.malloc.hugetlb=1") == on);
  CHECK(reads("glibc.malloc.hugetlb=1:glibc.malloc.check=3") == on);
  CHECK_FALSE(reads("glibc.malloc.hugetlb=0"));
  CHECK_FALSE(reads("glibc.malloc.check=3"));
  CHECK_FALSE(reads(""));
  CHECK_FALSE(reads("xglibc.malloc.hugetlb=1"));  // another tunable's name, not this one
}

TEST_CASE("huge page heap: a process that already has the setting is not executed again") {
  // With the tunable present (here: off), reexec_with_huge_page_heap returns at once; were it
  // to exec, this test process would be replaced and the run would never finish.
  // (GLIBC_TUNABLES only matters to glibc at a process's start: setting it here changes nothing
  // but what is read.)
  jali::test::ScopedEnv t("GLIBC_TUNABLES", "glibc.malloc.hugetlb=0");
  char arg0[] = "rt_tests";
  char* argv[] = {arg0, nullptr};
  jali::rt::reexec_with_huge_page_heap(argv);
  CHECK(std::string(std::getenv("GLIBC_TUNABLES")) == "glibc.malloc.hugetlb=0");
}
