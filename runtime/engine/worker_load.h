#pragma once
// Where one engine worker's time went over a run (Worker::load, Engine::worker_loads): the part
// spent servicing streams against the thread's whole CPU time. The difference is the price of
// waking up and going back to sleep (futex, context switch, spin), which per stream-second is
// what separates real-time capacity from the as-fast-as-possible throughput.
#include <cstdint>

namespace jali::engine {

struct WorkerLoad {
  std::int64_t busy_ns = 0;  // wall time inside service passes
  std::int64_t cpu_ns = 0;   // the thread's CPU time (CLOCK_THREAD_CPUTIME_ID at exit)
  std::uint64_t passes = 0;  // wake-ups that serviced something or stopped
  std::uint64_t services = 0;  // streams served (own and helped): about one per frame, not per block
  std::uint64_t helped_services = 0;  // services of a peer's streams (work stealing)
  std::uint64_t deferred_services = 0;  // services put off: the stream was busy on the other worker
};

// One service pass of a worker, for `jali bench --trace` (EngineConfig::pass_trace_capacity):
// its wall interval, the CPU time the thread was charged in it (much less than the wall time: the
// thread lost its CPU mid-pass) and what it served.
struct PassRecord {
  std::int64_t begin_ns = 0;  // steady clock
  std::int64_t end_ns = 0;
  std::int64_t cpu_ns = 0;
  std::uint32_t services = 0;  // own and helped
  std::uint32_t helped = 0;    // of a peer's streams
};

}  // namespace jali::engine
