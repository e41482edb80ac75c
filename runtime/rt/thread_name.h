#pragma once
// Names the calling thread (Linux: at most 15 characters, longer names are cut), so `top -H`,
// `perf` and a debugger tell the engine's threads apart: "jali-work0", "jali-sink", ...
// Called once at the top of a thread, before any real-time work (it is a system call).
#include <pthread.h>

#include <cstdio>

namespace jali::rt {

inline void name_this_thread(const char* name, int index = -1) noexcept {
  char buf[32];
  if (index >= 0)
    std::snprintf(buf, sizeof buf, "%.20s%d", name, index);
  else
    std::snprintf(buf, sizeof buf, "%.20s", name);
  buf[15] = '\0';  // the kernel's limit (16 with the terminator)
  pthread_setname_np(pthread_self(), buf);  // failure leaves the old name: nothing to do
}

}  // namespace jali::rt
