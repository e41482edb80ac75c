// ReadyStreams: a worker services exactly the streams marked since its last pass, and a mark
// that races with a pass is never lost.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "runtime/engine/ready_streams.h"

using jali::engine::ReadyStreams;

namespace {
std::vector<std::uint32_t> taken(ReadyStreams& r) {
  std::vector<std::uint32_t> out;
  r.take([&](std::uint32_t slot) { out.push_back(slot); });
  return out;
}
}  // namespace

TEST_CASE("ready streams: a pass takes each marked slot once, in slot order", "[engine][ready]") {
  ReadyStreams r;
  for (int i = 0; i < 130; ++i) CHECK(r.add_slot() == static_cast<std::uint32_t>(i));
  CHECK(r.slots() == 130);
  CHECK(taken(r).empty());
  r.mark(129);
  r.mark(3);
  r.mark(64);
  r.mark(3);  // already marked: still one service
  CHECK(taken(r) == std::vector<std::uint32_t>{3, 64, 129});
  CHECK(taken(r).empty());  // the pass cleared them
}

TEST_CASE("ready streams: a slot marked during a pass is taken by the next pass", "[engine][ready]") {
  ReadyStreams r;
  for (int i = 0; i < 70; ++i) r.add_slot();
  r.mark(1);
  std::vector<std::uint32_t> first;
  r.take([&](std::uint32_t slot) {
    first.push_back(slot);
    if (slot != 1) return;
    r.mark(1);   // the same stream gets more input while it is being serviced
    r.mark(69);  // another word, not reached yet in this pass: taken now or next time
  });
  const std::vector<std::uint32_t> second = taken(r);
  CHECK(first.front() == 1);
  // 69 is taken exactly once over the two passes, 1 once more after its re-mark.
  const auto count = [](const std::vector<std::uint32_t>& v, std::uint32_t s) { return std::count(v.begin(), v.end(), s); };
  CHECK(count(first, 69) + count(second, 69) == 1);
  CHECK(count(second, 1) == 1);
}

TEST_CASE("ready streams: every hand-over from many threads wakes the worker (no lost mark)", "[engine][ready]") {
  constexpr int kSlots = 200;
  constexpr int kProducers = 4;
  constexpr std::uint64_t kPerProducer = 20000;
  constexpr std::uint64_t kExpected = kProducers * kPerProducer;
  ReadyStreams r;
  for (int i = 0; i < kSlots; ++i) r.add_slot();
  // Per slot: items handed over (producer) and taken (worker). A producer publishes its item,
  // then marks; the worker sleeps until woken and counts what it finds for each taken slot.
  // It stops only when it has seen every item, so a mark whose wake-up were lost would leave it
  // asleep: the watchdog then wakes it and the test fails instead of hanging.
  std::vector<std::atomic<std::uint64_t>> produced(kSlots);
  std::vector<std::uint64_t> consumed(kSlots, 0);
  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p)
    producers.emplace_back([&, p] {
      for (std::uint64_t i = 0; i < kPerProducer; ++i) {
        const auto slot = static_cast<std::uint32_t>((i * 7 + static_cast<std::uint64_t>(p) * 13) % kSlots);
        produced[slot].fetch_add(1, std::memory_order_relaxed);
        r.mark(slot);
        if (i % 128 == 0) std::this_thread::yield();  // interleave with the worker's passes
      }
    });
  std::atomic<bool> done{false}, timed_out{false};
  std::thread watchdog([&] {
    for (int i = 0; i < 600 && !done.load(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!done.load()) {
      timed_out = true;
      r.ring();
    }
  });
  std::uint64_t total = 0;
  std::uint64_t passes = 0;
  while (total < kExpected && !timed_out.load()) {
    r.wait();
    ++passes;
    r.take([&](std::uint32_t slot) {
      const std::uint64_t now = produced[slot].load(std::memory_order_relaxed);
      total += now - consumed[slot];
      consumed[slot] = now;
    });
  }
  done = true;
  watchdog.join();
  for (auto& t : producers) t.join();
  CHECK_FALSE(timed_out.load());
  CHECK(total == kExpected);
  // Marks coalesce: far fewer wake-ups than hand-overs.
  std::printf("\nready streams: %llu hand-overs taken in %llu passes\n", static_cast<unsigned long long>(kExpected),
              static_cast<unsigned long long>(passes));
  CHECK(passes <= kExpected);
}
