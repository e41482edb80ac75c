#pragma once
// Marking code that runs on a real-time thread, and counting what it must never do.
//
// Contract: code inside a RealtimeScope (audio callbacks, file-replay delivery, engine workers
// per block) never allocates, frees, locks or blocks. Production builds only keep a
// thread-local depth (one increment on entry, one decrement on exit: no allocation, no lock,
// no system call). A test binary installs probes (tests/support/realtime_interposer.cpp
// replaces malloc/free and pthread_mutex_lock, or uses the sanitizer allocator hooks) that call
// count_*() below; those count only while the calling thread is inside a scope, so a test can
// run real device callbacks and assert "zero allocations, frees and locks after warm-up".
//
// Why not LLVM's RealtimeSanitizer: clang 14 (Debian 12) has none; this harness does the same
// job for the three things that matter here and also runs under ASan and TSan.
#include <cstdint>

namespace jali::rt {

// Totals over every thread since the last reset. Read from any thread.
struct RealtimeCounters {
  std::uint64_t allocations = 0;  // malloc/calloc/realloc/new/aligned allocs inside a scope
  std::uint64_t frees = 0;        // free/delete of a non-null pointer inside a scope
  std::uint64_t locks = 0;        // mutex/rwlock acquisitions (incl. try-locks) inside a scope
  std::uint64_t scopes = 0;       // how many scopes were entered (outermost only): proves coverage
};

// RAII: the constructing thread is real-time until the destructor. Nests (depth count).
// Must be destroyed on the thread that made it (it is a stack object; never move it).
class RealtimeScope {
 public:
  RealtimeScope() noexcept;
  ~RealtimeScope();
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;
};

// True while the calling thread is inside at least one RealtimeScope.
bool in_realtime_scope() noexcept;

RealtimeCounters realtime_counters() noexcept;
// Sets every counter to zero and returns the values it had (not one atomic snapshot across
// counters; call it when the real-time threads are quiet or at a warm-up boundary).
RealtimeCounters reset_realtime_counters() noexcept;

// Which probes a binary has installed (bit set), so a test can refuse to pass vacuously.
enum ProbeKind : std::uint32_t { kAllocationProbe = 1u, kLockProbe = 2u };
void mark_probe_installed(ProbeKind kind) noexcept;
std::uint32_t installed_probes() noexcept;

// Called by probes (allocator / lock interposers). Async-signal-safe, allocation-free, and a
// no-op outside a scope. Safe to call before main() and after static destruction.
void count_allocation() noexcept;
void count_free() noexcept;
void count_lock() noexcept;

}  // namespace jali::rt
