#include "runtime/rt/huge_page_heap.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace jali::rt {

namespace {

constexpr const char* kTunable = "glibc.malloc.hugetlb";

const char* tunables() {
  const char* t = std::getenv("GLIBC_TUNABLES");
  return t == nullptr ? "" : t;
}

// The value given to glibc.malloc.hugetlb in GLIBC_TUNABLES ("name=value:name=value"), or ""
// if it is not there.
std::string hugetlb_setting() {
  const std::string all = tunables();
  const std::string key = std::string(kTunable) + "=";
  std::size_t at = 0;
  while ((at = all.find(key, at)) != std::string::npos) {
    if (at == 0 || all[at - 1] == ':') {
      const std::size_t begin = at + key.size();
      return all.substr(begin, all.find(':', begin) - begin);
    }
    at += key.size();
  }
  return "";
}

}  // namespace

bool heap_uses_huge_pages() {
  if (!kHugePageHeapSupported) return false;
  const std::string v = hugetlb_setting();
  return v == "1" || v == "2";
}

void reexec_with_huge_page_heap(char** argv) {
  if (!kHugePageHeapSupported) return;
  if (std::strstr(tunables(), kTunable) != nullptr) return;
  const bool was_set = std::getenv("GLIBC_TUNABLES") != nullptr;
  const std::string before = tunables();
  const std::string value = (before.empty() ? "" : before + ":") + kTunable + "=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  // The program's own path, not /proc/self/exe, so the process keeps its name (ps, top, perf).
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    execv(self, argv);
  }
  // The exec failed: leave the environment as it was found.
  if (was_set)
    setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
}

}  // namespace jali::rt
