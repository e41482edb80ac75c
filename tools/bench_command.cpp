// `jali bench`: latency and throughput of the real pipeline, from the command line.
// Replays bundled speech (file replay -> audio ring -> engine workers -> OSC encoding -> UDP
// sendto -> a loopback receiver it starts itself) and reports per-frame compute time, latency
// beyond the look-ahead at the worker, at sendto and at the receiver, deadline misses, drops,
// CPU, memory and (--max) the real-time factor. --find-capacity searches the largest stream
// count with zero misses; --sweep-latency tabulates fidelity against the offline render per
// look-ahead; --compare prints ratios against a saved --json run. docs/bench.md.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tools/bench/bench_report.h"
#include "tools/bench/bench_run.h"
#include "coarticulation/vocabulary/input_error.h"
#include "tools/command.h"

namespace {

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(x >= 0.0) || x > 10000.0)
      throw jali::InputError("--sweep-latency: expected comma-separated look-aheads in ms (0..10000), got '" + item + "'");
    v.push_back(x);
  }
  if (v.empty()) throw jali::InputError("--sweep-latency: expected at least one look-ahead");
  return v;
}

nlohmann::json read_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw jali::InputError("--compare: cannot read " + path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw jali::InputError(path + ": not JSON (" + e.what() + ")");
  }
}

void progress(const char* line) { std::fprintf(stderr, "jali bench: capacity: %s\n", line); }

int run_bench_command(int argc, char** argv) {
  CLI::App app{"Benchmark the real pipeline: compute, latency, capacity, fidelity vs look-ahead", "jali bench"};
  jali::bench::BenchSettings s;
  bool max = false, realtime = false, json = false, find_capacity = false;
  std::string compare, sweep;
  int capacity_limit = 4096;
  app.add_option("--streams", s.streams, "concurrent streams (replicas of the bundled utterance)")->check(CLI::Range(1, 65536));
  app.add_option("--workers", s.workers, "engine worker threads")->check(CLI::Range(1, 256));
  app.add_option("--seconds", s.seconds, "seconds of audio per stream")->check(CLI::Range(0.1, 86400.0));
  app.add_option("--latency", s.latency_ms, "look-ahead L in ms")->check(CLI::Range(0.0, 10000.0));
  app.add_option("--fps", s.fps, "frames per second")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--rate", s.rate, "sample rate in Hz (the 48 kHz utterance is resampled)")->check(CLI::Range(8000, 192000));
  app.add_option("--profile", s.profile, "wire profile: native, vmc, arkit, oculus, ...");
  app.add_option("--deadline", s.deadline_ms, "deadline D in ms (emit - audio arrival)")->check(CLI::Range(0.001, 10000.0));
  app.add_option("--aligner-lag", s.aligner_lag_ms, "phonemes released at their end + this (ms)")->check(CLI::Range(0.0, 60000.0));
  app.add_option("--block", s.block, "samples per replayed audio block")->check(CLI::Range(1, 65536));
  app.add_option("--rt-priority", s.realtime_priority, "SCHED_FIFO priority of the engine workers (sinks one below); 0 = normal")->check(CLI::Range(0, 99));
  app.add_option("--steal-after", s.steal_after_ms, "work stealing: a worker helps a peer whose streams waited this long (ms; 0 = never; default 0.5)")->check(CLI::Range(0.0, 1000.0));
  app.add_option("--hold-cpu", s.hold_cpu_ms, "real time: hold the first CPU this long (ms) every --hold-every with a SCHED_FIFO 99 thread, workers pinned, as a host taking a vCPU away (0 = off)")->check(CLI::Range(0.0, 1000.0));
  app.add_option("--hold-every", s.hold_every_ms, "--hold-cpu: period of the holds (ms, default 200)")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--cpu-latency", s.cpu_latency_us, "real time: CPU latency QoS to hold during the run (us; 0 = idle CPUs poll instead of halting, the default; -1 = no request)")->check(CLI::Range(-1, 100000));
  app.add_option("--feeder-tick", s.feeder_tick_ms, "real time: simulated devices served on this tick (ms; 0 = one wake per block)")->check(CLI::Range(0.0, 100.0));
  auto* trace = app.add_option("--trace", s.trace_path, "write the run's worker passes, feeder ticks, deadline misses and platform stalls to this CSV, and summarise where the misses fell (docs/bench.md)");
  app.add_option("--audio", s.audio, "speech audio (default: bundled human_alsa_front_left.wav)");
  app.add_option("--phonemes", s.phonemes, "its aligned phonemes (TextGrid or JSON lines)");
  auto* rt = app.add_flag("--realtime", realtime, "pace the replay at real time (default)");
  app.add_flag("--max", max, "as fast as possible: throughput (real-time factor)")->excludes(rt);
  app.add_flag("--json", json, "print one JSON object instead of the table");
  app.add_option("--compare", compare, "print ratios against a saved `--json` run");
  auto* fc = app.add_flag("--find-capacity", find_capacity,
                          "largest stream count with zero drops and no deadline miss outside a platform stall (real time)");
  app.add_flag("--strict-misses", s.strict_misses, "--find-capacity: count every deadline miss, platform stalls too");
  app.add_flag("--in-phase", s.in_phase, "every stream plays the material from the same instant (default: stream i plays it from i/N of an utterance in, so the streams also end one after another)");
  app.add_option("--stagger", s.stagger, "real time: spread the simulated devices' start instants over one block period (block, the default), one frame period (frame: voices started at unrelated times) or not at all (none: one device)")->check(CLI::IsMember({"block", "frame", "none"}));
  app.add_option("--capacity-limit", capacity_limit, "upper bound of the capacity search")->check(CLI::Range(1, 65536));
  app.add_option("--capacity-trials", s.capacity_trials, "--find-capacity: a stream count passes only if each of K trials does (default 1)")->check(CLI::Range(1, 100));
  auto* sw = app.add_option("--sweep-latency", sweep, "comma-separated look-aheads (ms): fidelity vs the offline render")->excludes(fc);
  trace->excludes(fc)->excludes(sw);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  s.realtime = !max;

  if (!sweep.empty()) {
    const auto latencies = parse_list(sweep);
    const auto rows = jali::bench::sweep_latency(s, latencies);
    if (json) std::cout << nlohmann::json{{"sweep", jali::bench::sweep_to_json(rows)}}.dump(2) << "\n";
    else std::cout << jali::bench::format_sweep(rows, s);
    return 0;
  }

  nlohmann::json baseline;
  if (!compare.empty()) baseline = read_baseline(compare);  // before running: fail fast

  jali::bench::BenchResult r;
  int capacity = -1;
  if (find_capacity) {
    if (max) throw jali::InputError("--find-capacity searches real-time runs; drop --max");
    auto c = jali::bench::find_capacity(s, capacity_limit, progress);
    capacity = c.streams;
    if (capacity == 0) {
      std::fprintf(stderr, "jali bench: capacity: not even %d stream(s) ran without misses\n", s.streams);
      return 1;
    }
    r = std::move(c.at_capacity);
  } else {
    r = jali::bench::run_bench(s);
  }
  nlohmann::json j = jali::bench::to_json(r);
  if (capacity >= 0) j["capacity_streams"] = capacity;
  if (json) std::cout << j.dump(2) << "\n";
  else {
    std::cout << jali::bench::format_table(r);
    if (capacity >= 0)
      std::cout << "  capacity: " << capacity << " streams with zero drops and "
                << (s.strict_misses ? "zero deadline misses" : "no deadline miss outside a platform stall")
                << (s.capacity_trials > 1 ? " in each of " + std::to_string(s.capacity_trials) + " trials\n" : "\n");
  }
  if (!compare.empty()) (json ? std::cerr : std::cout) << jali::bench::format_compare(j, baseline);
  return 0;
}

const jali::cli::CommandRegistration kRegistration{
    "bench", "latency/throughput benchmark of the real pipeline (UDP loopback, capacity, look-ahead sweep)",
    run_bench_command};

}  // namespace
