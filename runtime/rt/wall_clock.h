#pragma once
// The runtime's clocks, in integer nanoseconds; every reading of "now" goes through these.
//   steady_now_ns: std::chrono::steady_clock. Monotonic, never jumps with NTP: what the engine
//     measures with (arrival, emit and presentation instants, deadlines). Readable on real-time
//     threads (a vDSO call, no lock, no allocation).
//   unix_now_ns: std::chrono::system_clock, since the Unix epoch: only for what leaves the
//     process with a calendar time (OSC time tags, received datagrams' arrival in `jali dump`).
#include <chrono>
#include <cstdint>

namespace jali::rt {

inline std::int64_t steady_now_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

inline std::int64_t unix_now_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace jali::rt
