#include "tools/cpu_latency_option.h"

#include <CLI/CLI.hpp>

namespace jali::cli {

void add_cpu_latency_option(CLI::App& app, int& microseconds) {
  app.add_option("--cpu-latency", microseconds,
                 "hold a CPU latency QoS request while running (us; 0 = idle CPUs poll instead of halting: "
                 "fewer late frames, more power; -1 = none, the default; needs root)")
      ->check(CLI::Range(-1, 100000));
}

std::string cpu_latency_note(const rt::CpuLatencyRequest& request) {
  return request.microseconds() < 0 ? "" : "; " + request.text();
}

}  // namespace jali::cli
