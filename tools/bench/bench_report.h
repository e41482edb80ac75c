#pragma once
// How `jali bench` reports: the JSON object (schema in docs/bench.md), the human table, the
// look-ahead sweep table, and the ratios against a saved baseline (--compare).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/bench/bench_run.h"

namespace jali::bench {

nlohmann::json to_json(const BenchResult& r);
std::string format_table(const BenchResult& r);
std::string format_sweep(const std::vector<SweepRow>& rows, const BenchSettings& s);
nlohmann::json sweep_to_json(const std::vector<SweepRow>& rows);

// One line per compared figure: "compute_us.p99  12.1 -> 10.3  x0.85 (better)". Lower is
// better for times, memory, misses and drops; higher for realtime_factor. Figures missing from
// either side are listed as such. Throws jali::InputError if `baseline` is not a bench object.
std::string format_compare(const nlohmann::json& current, const nlohmann::json& baseline);

}  // namespace jali::bench
