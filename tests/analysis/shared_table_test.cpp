// analysis::SharedTable: equal tables share one storage, whoever builds them, from any thread.
#include <catch2/catch.hpp>

#include <thread>
#include <vector>

#include "analysis/feature_extractor.h"
#include "analysis/shared_table.h"

using jali::analysis::SharedTable;

TEST_CASE("shared table: equal contents share storage, different contents do not, values are kept") {
  const std::vector<float> a{0.25f, 0.5f, 1.0f, 0.5f, 0.25f};
  const SharedTable<float> t1(a);
  const SharedTable<float> t2(a);
  CHECK(t1.data() == t2.data());
  REQUIRE(t1.size() == a.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(t1[i] == a[i]);

  std::vector<float> b = a;
  b[4] = 0.125f;  // same size and hash prefix, one value apart
  const SharedTable<float> t3(b);
  CHECK(t3.data() != t1.data());
  CHECK(t3[4] == 0.125f);
  const SharedTable<float> t4(std::vector<float>(a.begin(), a.end() - 1));  // a prefix
  CHECK(t4.data() != t1.data());
  CHECK(t4.size() == a.size() - 1);

  // -0.0 and 0.0 compare equal as numbers but are different tables (bytes decide).
  const SharedTable<double> z1(std::vector<double>{0.0, 1.0});
  const SharedTable<double> z2(std::vector<double>{-0.0, 1.0});
  CHECK(z1.data() != z2.data());

  // A table outlives the objects that built it (the intern set keeps it).
  const float* kept = nullptr;
  {
    const SharedTable<float> tmp(std::vector<float>{3.0f, 4.0f});
    kept = tmp.data();
  }
  CHECK(SharedTable<float>(std::vector<float>{3.0f, 4.0f}).data() == kept);
}

TEST_CASE("shared table: threads building the same table at once all get the one copy") {
  std::vector<float> values(3001);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i) * 0.001f;
  std::vector<const float*> seen(8, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 50; ++k) seen[t] = SharedTable<float>(values).data();
    });
  for (auto& th : threads) th.join();
  for (const float* p : seen) CHECK(p == seen[0]);
}

TEST_CASE("shared table: two extractors with one configuration give the same frames as ever") {
  // The tables are shared, the state is not: two streams fed different audio stay independent.
  jali::FeatureConfig c;
  c.sample_rate = 48000;
  jali::FeatureExtractor a(c), b(c), fresh(c);  // all three share their tables
  std::vector<float> tone(48000), silence(48000, 0.0f);
  for (std::size_t i = 0; i < tone.size(); ++i) tone[i] = 0.3f * static_cast<float>((i % 320) < 160 ? 1 : -1);
  std::vector<jali::FeatureFrame> fa(a.max_frames(tone.size())), fb(fa.size()), ff(fa.size());
  const std::size_t na = a.process(tone, fa);
  const std::size_t nb = b.process(silence, fb);
  const std::size_t nf = fresh.process(tone, ff);
  REQUIRE(na > 50);
  REQUIRE(na == nf);
  REQUIRE(nb == na);
  for (std::size_t i = 0; i < na; ++i) {
    CHECK(fa[i].intensity_db == ff[i].intensity_db);
    CHECK(fa[i].f0_hz == ff[i].f0_hz);
    CHECK(fb[i].intensity_db == -300.0f);
  }
}
