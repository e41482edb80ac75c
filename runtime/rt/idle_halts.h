#pragma once
// How often the CPUs have entered an idle state deeper than polling (cpuidle's per-state
// `usage` counters under /sys/devices/system/cpu/cpu*/cpuidle/, every state but "POLL").
//
// Why: rt::CpuLatencyRequest asks the kernel to keep idle CPUs polling; whether it did is seen
// here. With a 0 µs request held, the count does not move (on this VM: haltpoll's one deeper
// state has a 1 µs exit latency); without it, an idle vCPU halts thousands of times a second.
//
// Threads: any (reads files; not for real-time threads).
#include <cstdint>

namespace jali::rt {

// Entries into non-polling idle states since boot, all CPUs together; -1 if the machine shows
// no cpuidle counters (no cpuidle driver, or /sys not mounted).
std::int64_t idle_halts_so_far() noexcept;

}  // namespace jali::rt
