#pragma once
// Real-time scheduling for the engine's own threads (workers), as audio servers do for theirs
// (JACK, PipeWire): under SCHED_FIFO a worker woken by its inbox runs at once instead of waiting
// for the fair scheduler to give it a slice behind the feeder, the sink and whatever else shares
// the cores. The kernel's RT throttling (sched_rt_runtime_us) still leaves the other threads 5 %.
//
// Threads: the control thread, after the thread started and before it does real-time work.
#include <string>
#include <thread>

namespace jali::rt {

// Puts `thread` under SCHED_FIFO at `priority` (1..99; 0 = back to normal scheduling, SCHED_OTHER). Returns an empty
// string on success, else why not (typically: no permission, i.e. not root and no rtprio limit);
// the thread then keeps running at normal priority.
std::string set_fifo_priority(std::thread& thread, int priority);

// How a thread asked for `priority` ended up: "SCHED_FIFO N", or "normal (why)" when `refused`
// (set_fifo_priority's answer) is not empty.
std::string scheduling_text(int priority, const std::string& refused);

}  // namespace jali::rt
