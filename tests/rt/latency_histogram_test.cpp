// The latency histograms (runtime/rt/latency_histogram.h): the coarse one each stream keeps and
// the fine one the bench reports with.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>

#include "runtime/rt/latency_histogram.h"

using namespace jali;
using jali::rt::FineHistogram;

TEST_CASE("per-stream latency histogram: quantiles bound the recorded values within a quarter octave", "[engine][stats]") {
  rt::CoarseHistogram h;
  CHECK(h.quantile(0.5) == 0);
  for (int i = 0; i < 99; ++i) h.record(50'000);  // 50 µs
  h.record(3'000'000);                            // one 3 ms outlier
  const auto p50 = h.quantile(0.5);
  CHECK(p50 >= 50'000);
  CHECK(p50 <= 50'000 * 5 / 4);
  CHECK(h.quantile(0.99) == p50);
  CHECK(h.quantile(1.0) == 3'000'000);  // capped by the exact maximum
  CHECK(h.max() == 3'000'000);
  CHECK(h.mean() == Approx((99 * 50'000.0 + 3'000'000.0) / 100));
  for (std::int64_t ns : {0LL, 3LL, 999LL, 1000LL, 1024LL, 1500LL, 2047LL, 2048LL, 123456LL, 7'000'000'000LL}) {
    const int b = rt::CoarseHistogram::index_of(ns);
    REQUIRE(b >= 0);
    REQUIRE(b < rt::CoarseHistogram::kBuckets);
    CHECK(rt::CoarseHistogram::upper_of(b) >= ns);
    CHECK(rt::CoarseHistogram::upper_of(b) <= std::max<std::int64_t>(ns * 5 / 4, 3));
  }
}

TEST_CASE("histogram: values are exact below 128 and within 1/128 above, quantiles by rank") {
  FineHistogram h;
  CHECK(h.quantile(0.5) == 0);
  for (std::int64_t v = 0; v < 128; ++v) CHECK(FineHistogram::upper_of(FineHistogram::index_of(v)) == v);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const auto v = static_cast<std::int64_t>(rng() % (std::uint64_t{1} << 39));
    const std::int64_t up = FineHistogram::upper_of(FineHistogram::index_of(v));
    REQUIRE(up >= v);
    REQUIRE(static_cast<double>(up - v) <= static_cast<double>(v) / 128.0);
  }
  for (std::int64_t v = 1; v <= 1000; ++v) h.record(v * 1000);  // 1 µs .. 1 ms
  CHECK(h.count() == 1000);
  CHECK(h.max() == 1'000'000);
  CHECK(h.min() == 1000);
  CHECK(h.quantile(1.0) == 1'000'000);
  const auto p50 = static_cast<double>(h.quantile(0.5));
  CHECK(p50 >= 500'000.0);
  CHECK(p50 <= 500'000.0 * (1.0 + 1.0 / 128));
  const auto p99 = static_cast<double>(h.quantile(0.99));
  CHECK(p99 >= 990'000.0);
  CHECK(p99 <= 990'000.0 * (1.0 + 1.0 / 128));
  FineHistogram g;
  g.record(5'000'000);
  g.merge(h);
  CHECK(g.count() == 1001);
  CHECK(g.max() == 5'000'000);
  h.record(-5);  // clamped to 0, counted
  CHECK(h.min() == 0);
}
