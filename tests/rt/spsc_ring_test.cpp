// rt::SpscRing: exact capacity, FIFO order across the wrap, bulk pushes all-or-nothing, the
// counters two threads read, and a producer/consumer pair under real scheduling.
#include <catch2/catch.hpp>

#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/spsc_ring.h"

using jali::rt::SpscRing;

TEST_CASE("spsc ring: holds exactly its capacity, in order, across the wrap", "[rt][ring]") {
  SpscRing<int> ring(5);  // storage 8 slots, bound 5
  CHECK(ring.capacity() == 5);
  CHECK(ring.front() == nullptr);
  int out = -1;
  CHECK_FALSE(ring.try_pop(out));
  for (int round = 0; round < 4; ++round) {  // 20 items through 8 slots: wraps twice
    for (int i = 0; i < 5; ++i) REQUIRE(ring.try_push(round * 10 + i));
    CHECK_FALSE(ring.try_push(99));
    CHECK(ring.free_space() == 0);
    REQUIRE(ring.front() != nullptr);
    CHECK(*ring.front() == round * 10);
    for (int i = 0; i < 5; ++i) {
      REQUIRE(ring.try_pop(out));
      CHECK(out == round * 10 + i);
    }
    CHECK(ring.free_space() == 5);
  }
  CHECK(ring.pushed() == 20);
  CHECK(ring.popped() == 20);
  CHECK_THROWS_AS(SpscRing<int>(0), std::invalid_argument);
}

TEST_CASE("spsc ring: a bulk push fits whole or not at all, a bulk pop takes what there is", "[rt][ring]") {
  SpscRing<float> ring(8);
  const std::vector<float> six{1, 2, 3, 4, 5, 6};
  REQUIRE(ring.try_push(std::span<const float>(six)));
  CHECK_FALSE(ring.try_push(std::span<const float>(six)));  // 6 > 2 free: nothing copied
  CHECK(ring.pushed() == 6);
  std::vector<float> got(4);
  CHECK(ring.pop(got) == 4);
  CHECK(got == std::vector<float>{1, 2, 3, 4});
  REQUIRE(ring.try_push(std::span<const float>(six)));  // wraps: 2 at the end, 4 at the start
  std::vector<float> rest(16);
  CHECK(ring.pop(rest) == 8);
  CHECK(std::vector<float>(rest.begin(), rest.begin() + 8) == std::vector<float>{5, 6, 1, 2, 3, 4, 5, 6});
  CHECK(ring.pop(rest) == 0);
}

TEST_CASE("spsc ring: two threads hand over every item once, in order, without allocating", "[rt][ring]") {
  constexpr std::uint64_t kItems = 200'000;
  SpscRing<std::uint64_t> ring(64);
  jali::rt::reset_realtime_counters();
  std::thread producer([&] {
    jali::rt::RealtimeScope realtime;
    for (std::uint64_t i = 0; i < kItems;)
      if (ring.try_push(i)) ++i;
  });
  std::uint64_t expected = 0;
  bool ordered = true;
  {
    jali::rt::RealtimeScope realtime;
    std::uint64_t buffer[16];
    while (expected < kItems) {
      const std::size_t n = ring.pop(std::span<std::uint64_t>(buffer));
      for (std::size_t k = 0; k < n; ++k) ordered = ordered && buffer[k] == expected++;
    }
  }
  producer.join();
  const jali::rt::RealtimeCounters counters = jali::rt::realtime_counters();
  CHECK(ordered);
  CHECK(ring.pushed() == kItems);
  CHECK(ring.popped() == kItems);
  CHECK(counters.scopes == 2);
  CHECK(counters.allocations == 0);
  CHECK(counters.frees == 0);
  CHECK(counters.locks == 0);
}
