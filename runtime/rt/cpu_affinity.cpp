#include "runtime/rt/cpu_affinity.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cstring>

namespace jali::rt {

namespace {
cpu_set_t usable_set() noexcept {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) CPU_SET(0, &set);
  return set;
}
}  // namespace

int usable_cpu_count() noexcept {
  const cpu_set_t set = usable_set();
  return std::max(1, CPU_COUNT(&set));
}

int usable_cpu(int index) noexcept {
  const cpu_set_t set = usable_set();
  const int wanted = index % usable_cpu_count();
  for (int cpu = 0, seen = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &set)) continue;
    if (seen++ == wanted) return cpu;
  }
  return 0;
}

std::string pin_thread(std::thread& thread, int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return "CPU " + std::to_string(cpu) + " out of range";
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int err = pthread_setaffinity_np(thread.native_handle(), sizeof set, &set);
  if (err != 0) return "pinning to CPU " + std::to_string(cpu) + ": " + std::strerror(err);
  return {};
}

}  // namespace jali::rt
