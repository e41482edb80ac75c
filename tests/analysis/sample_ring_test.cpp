// SampleRing: every view it may give (up to its longest view, anywhere in the kept history,
// across the wrap or not) holds exactly the samples pushed, whether the whole ring is doubled
// or only its first slots.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "analysis/sample_ring.h"

namespace {

void check_every_view(const jali::analysis::SampleRing<float>& ring, const std::vector<float>& pushed) {
  const auto end = static_cast<std::int64_t>(pushed.size());
  const auto oldest = std::max<std::int64_t>(0, end - static_cast<std::int64_t>(ring.capacity()));
  for (const std::size_t n : {std::size_t{1}, std::size_t{7}, ring.longest_view()}) {
    for (std::int64_t first = oldest; first + static_cast<std::int64_t>(n) <= end; first += 5) {
      const auto v = ring.view(first, n);
      bool same = true;
      for (std::size_t i = 0; i < n; ++i) same = same && v[i] == pushed[static_cast<std::size_t>(first) + i];
      if (!same) FAIL_CHECK("view [" << first << ", +" << n << ") differs after " << end << " samples");
    }
  }
}

}  // namespace

TEST_CASE("SampleRing views hold the pushed samples across many wraps, fully or partly doubled", "[analysis][ring]") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> chunk(0, 70);
  for (const std::size_t longest : {std::size_t{0}, std::size_t{40}, std::size_t{64}}) {
    INFO("longest view " << longest);
    jali::analysis::SampleRing<float> ring(64, longest);
    CHECK(ring.capacity() == 64);
    CHECK(ring.longest_view() == (longest == 0 ? 64 : longest));
    std::vector<float> pushed;
    for (int round = 0; round < 60; ++round) {
      std::vector<float> block(static_cast<std::size_t>(chunk(rng)));
      for (float& x : block) x = static_cast<float>(pushed.size() + (&x - block.data())) + 0.25f;
      if (round % 3 == 0) {
        for (const float x : block) ring.push(x);  // one at a time
      } else {
        ring.push(std::span<const float>(block));
      }
      pushed.insert(pushed.end(), block.begin(), block.end());
      CHECK(ring.end() == static_cast<std::int64_t>(pushed.size()));
      check_every_view(ring, pushed);
    }
    CHECK(pushed.size() > 10 * ring.capacity());
  }
}
