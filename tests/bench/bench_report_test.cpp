// The bench's report: the --compare table's ratios and verdicts.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>

#include "coarticulation/vocabulary/input_error.h"
#include "tools/bench/bench_report.h"

using nlohmann::json;

TEST_CASE("bench: --compare ratios and verdicts") {
  const json base = {{"streams", 1}, {"workers", 1}, {"compute_us", {{"p50", 10.0}, {"p99", 20.0}}},
                     {"latency_ms", {{"p99", 0.5}}}, {"realtime_factor", 100.0}};
  const json cur = {{"streams", 2}, {"workers", 1}, {"compute_us", {{"p50", 5.0}, {"p99", 40.0}}},
                    {"latency_ms", {{"p99", 0.5}}}, {"realtime_factor", 200.0}};
  const std::string out = jali::bench::format_compare(cur, base);
  CHECK(out.find("x0.500  better") != std::string::npos);   // compute p50 halved
  CHECK(out.find("x2.000  worse") != std::string::npos);    // compute p99 doubled
  CHECK(out.find("x1.000  same") != std::string::npos);     // latency p99
  CHECK(out.find("x2.000  better") != std::string::npos);   // realtime factor doubled
  CHECK(out.find("streams differ") != std::string::npos);
  CHECK(out.find("compute_us.p999") != std::string::npos);  // missing: listed
  CHECK(out.find("note: settings") == std::string::npos);   // neither has settings
  // Settings that differ are noted (a trace file's name is not a setting of the run).
  json cur_set = cur, base_set = base;
  cur_set["settings"] = {{"stagger", "frame"}, {"latency_ms", 40.0}, {"trace", "a.csv"}, {"mode", "realtime"}};
  base_set["settings"] = {{"stagger", "block"}, {"latency_ms", 40.0}, {"trace", "b.csv"}};
  const std::string noted = jali::bench::format_compare(cur_set, base_set);
  CHECK(noted.find("note: settings.stagger differ (\"frame\" vs \"block\" in the baseline)") != std::string::npos);
  CHECK(noted.find("settings.latency_ms") == std::string::npos);
  CHECK(noted.find("settings.trace") == std::string::npos);
  CHECK(noted.find("settings.mode") == std::string::npos);  // not in the baseline: nothing to compare
  CHECK_THROWS_AS(jali::bench::format_compare(cur, json::array()), jali::InputError);
}
