#pragma once
// The calling thread's CPU time in nanoseconds (CLOCK_THREAD_CPUTIME_ID); 0 if the clock cannot
// be read. A system call (no vDSO for it): for traces and probes, not for every frame.
#include <time.h>

#include <cstdint>

namespace jali::rt {

inline std::int64_t thread_cpu_ns() noexcept {
  timespec t{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) != 0) return 0;
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

}  // namespace jali::rt
