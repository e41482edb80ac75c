// The phoneme ingest queue (bounded, lock-free, several producers).
#include <catch2/catch.hpp>
#include <thread>
#include <vector>

#include "runtime/engine/phoneme_queue.h"

using namespace jali;
using namespace jali::engine;

namespace {
TimedPhoneme event(std::uint32_t producer, std::uint64_t seq) {
  TimedPhoneme t;
  t.event.phoneme = Phoneme::AA;
  t.event.start = MediaTime(static_cast<double>(seq));
  t.event.end = MediaTime(static_cast<double>(seq) + 0.5);
  t.event.word = producer;
  t.release_sample = seq;
  return t;
}
}  // namespace

TEST_CASE("phoneme queue holds exactly its capacity and counts every drop", "[engine][queue][fault]") {
  PhonemeQueue q(10);
  for (std::uint64_t i = 0; i < 25; ++i) q.try_push(event(0, i));
  CHECK(q.pushed() == 10);
  CHECK(q.dropped() == 15);
  TimedPhoneme out;
  for (std::uint64_t i = 0; i < 10; ++i) {
    REQUIRE(q.try_pop(out));
    CHECK(out.release_sample == i);  // FIFO: the first ten survived
  }
  CHECK_FALSE(q.try_pop(out));
  // Room again once drained.
  CHECK(q.try_push(event(0, 99)));
  CHECK_THROWS_AS(PhonemeQueue(0), std::invalid_argument);
}

TEST_CASE("phoneme queue under several producers: bounded, per-producer order, nothing lost silently",
          "[engine][queue]") {
  PhonemeQueue q(256);
  constexpr std::uint64_t kPerProducer = 20000;
  std::atomic<bool> done{false};
  std::vector<std::uint64_t> next(3, 0);
  std::uint64_t popped = 0;
  bool ordered = true;
  std::thread consumer([&] {
    TimedPhoneme out;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      while (q.try_pop(out)) {
        ++popped;
        const auto p = out.event.word;
        if (out.release_sample < next[p]) ordered = false;
        next[p] = out.release_sample + 1;
      }
      if (finished) break;
      std::this_thread::yield();
    }
  });
  std::vector<std::thread> producers;
  for (std::uint32_t p = 0; p < 3; ++p)
    producers.emplace_back([&, p] {
      for (std::uint64_t i = 0; i < kPerProducer; ++i) q.try_push(event(p, i));
    });
  for (auto& t : producers) t.join();
  done.store(true, std::memory_order_release);
  consumer.join();
  CHECK(ordered);
  CHECK(q.pushed() + q.dropped() == 3 * kPerProducer);
  CHECK(popped == q.pushed());
}

