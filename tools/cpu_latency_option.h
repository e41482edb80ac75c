#pragma once
// --cpu-latency for the commands that run the engine live (`jali live`, `jali stream`): a CPU
// latency QoS request held while the command runs (rt::CpuLatencyRequest), off by default since
// idle CPUs then spin. `jali bench` has its own, on by default (it measures a tuned machine).
#include <string>

#include "runtime/rt/cpu_latency_request.h"

namespace CLI {
class App;
}

namespace jali::cli {

// Registers --cpu-latency US on `app` (-1 = no request, the default); parsing fills
// `microseconds`, which must outlive the parse.
void add_cpu_latency_option(CLI::App& app, int& microseconds);

// For the command's "threads:" line: "; " + what the request got, or "" when none was asked.
std::string cpu_latency_note(const rt::CpuLatencyRequest& request);

}  // namespace jali::cli
