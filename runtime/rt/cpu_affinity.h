#pragma once
// Pinning a thread to one CPU. The engine does not pin by default (the scheduler balances its
// threads), but a benchmark that holds one CPU to see what the engine does when the host takes a
// vCPU away has to: otherwise the guest's scheduler simply moves the held worker to the other
// CPU, which a host stall never allows (`jali bench --hold-cpu`).
//
// Threads: the control thread, after the thread started.
#include <string>
#include <thread>

namespace jali::rt {

// CPUs this process may run on (at least 1).
int usable_cpu_count() noexcept;

// The `index`-th CPU this process may run on, wrapping around (index >= 0).
int usable_cpu(int index) noexcept;

// Lets `thread` run on `cpu` only. Returns an empty string on success, else why not.
std::string pin_thread(std::thread& thread, int cpu);

}  // namespace jali::rt
