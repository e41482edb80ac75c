// shared_analysis_tables(): equal analysis tables share one storage, whoever builds them, from any
// thread; extractors that use it give the frames they always gave.
#include <catch2/catch.hpp>

#include <thread>
#include <vector>

#include "analysis/feature_extractor.h"
#include "analysis/shared_table.h"
#include "runtime/pipeline/analysis_tables.h"

using jali::analysis::SharedTable;

namespace {
template <typename T>
SharedTable<T> interned(std::vector<T> v) {
  return jali::shared_analysis_tables().intern(SharedTable<T>(std::move(v)));
}
}  // namespace

TEST_CASE("analysis tables: equal contents share storage, different contents do not, values are kept") {
  const std::vector<float> a{0.25f, 0.5f, 1.0f, 0.5f, 0.25f};
  const SharedTable<float> t1 = interned(a);
  const SharedTable<float> t2 = interned(a);
  CHECK(t1.data() == t2.data());
  REQUIRE(t1.size() == a.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(t1[i] == a[i]);
  // Without the interner a table is its own.
  CHECK(SharedTable<float>(a).data() != t1.data());

  std::vector<float> b = a;
  b[4] = 0.125f;  // same size and hash prefix, one value apart
  const SharedTable<float> t3 = interned(b);
  CHECK(t3.data() != t1.data());
  CHECK(t3[4] == 0.125f);
  const SharedTable<float> t4 = interned(std::vector<float>(a.begin(), a.end() - 1));  // a prefix
  CHECK(t4.data() != t1.data());
  CHECK(t4.size() == a.size() - 1);

  // -0.0 and 0.0 compare equal as numbers but are different tables (bytes decide).
  CHECK(interned(std::vector<double>{0.0, 1.0}).data() != interned(std::vector<double>{-0.0, 1.0}).data());

  // A table outlives the objects that built it (the set keeps it).
  const float* kept = interned(std::vector<float>{3.0f, 4.0f}).data();
  CHECK(interned(std::vector<float>{3.0f, 4.0f}).data() == kept);
}

TEST_CASE("analysis tables: threads interning the same table at once all get the one copy") {
  std::vector<float> values(3001);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i) * 0.001f;
  std::vector<const float*> seen(8, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 50; ++k) seen[t] = interned(values).data();
    });
  for (auto& th : threads) th.join();
  for (const float* p : seen) CHECK(p == seen[0]);
}

TEST_CASE("analysis tables: extractors sharing them give the same frames as one with its own") {
  // The tables are shared, the state is not: two streams fed different audio stay independent.
  jali::FeatureConfig own;
  own.sample_rate = 48000;
  jali::FeatureConfig shared = own;
  shared.table_interner = &jali::shared_analysis_tables();
  jali::FeatureExtractor a(shared), b(shared), alone(own);
  std::vector<float> tone(48000), silence(48000, 0.0f);
  for (std::size_t i = 0; i < tone.size(); ++i) tone[i] = 0.3f * static_cast<float>((i % 320) < 160 ? 1 : -1);
  std::vector<jali::FeatureFrame> fa(a.max_frames(tone.size())), fb(fa.size()), f1(fa.size());
  const std::size_t na = a.process(tone, fa);
  const std::size_t nb = b.process(silence, fb);
  const std::size_t n1 = alone.process(tone, f1);
  REQUIRE(na > 50);
  REQUIRE(na == n1);
  REQUIRE(nb == na);
  for (std::size_t i = 0; i < na; ++i) {
    CHECK(fa[i].intensity_db == f1[i].intensity_db);
    CHECK(fa[i].hf_intensity_db == f1[i].hf_intensity_db);
    CHECK(fa[i].f0_hz == f1[i].f0_hz);
    CHECK(fb[i].intensity_db == -300.0f);
  }
}
