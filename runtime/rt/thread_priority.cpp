#include "runtime/rt/thread_priority.h"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace jali::rt {

std::string set_fifo_priority(std::thread& thread, int priority) {
  if (priority < 0 || priority > 99) return "real-time priority must be 1..99 (0: normal)";
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(thread.native_handle(), priority == 0 ? SCHED_OTHER : SCHED_FIFO, &param);
  if (err != 0) return std::string("SCHED_FIFO priority ") + std::to_string(priority) + ": " + std::strerror(err);
  return {};
}

std::string scheduling_text(int priority, const std::string& refused) {
  return refused.empty() ? "SCHED_FIFO " + std::to_string(priority) : "normal (" + refused + ")";
}

}  // namespace jali::rt
