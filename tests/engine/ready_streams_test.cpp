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

TEST_CASE("ready streams: pending_since_ns is the first mark since the last take", "[engine][ready]") {
  ReadyStreams r;
  for (int i = 0; i < 3; ++i) r.add_slot();
  CHECK(r.pending_since_ns() == 0);
  const std::int64_t before = jali::rt::steady_now_ns();
  r.mark(2);
  const std::int64_t first = r.pending_since_ns();
  CHECK(first >= before);
  CHECK(first <= jali::rt::steady_now_ns());
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  r.mark(0);  // a later mark does not move it: the oldest waiting mark is what counts
  CHECK(r.pending_since_ns() == first);
  CHECK(taken(r) == std::vector<std::uint32_t>{0, 2});
  CHECK(r.pending_since_ns() == 0);
}

TEST_CASE("ready streams: remark is taken by the next pass but does not ring", "[engine][ready]") {
  ReadyStreams r;
  for (int i = 0; i < 2; ++i) r.add_slot();
  r.remark(1);
  CHECK(r.pending_since_ns() != 0);  // a helper can still see it waiting
  const auto t0 = std::chrono::steady_clock::now();
  r.wait_for(std::chrono::milliseconds(20));  // nothing rang: times out
  CHECK(std::chrono::steady_clock::now() - t0 >= std::chrono::milliseconds(15));
  CHECK(taken(r) == std::vector<std::uint32_t>{1});
}

TEST_CASE("ready streams: marks that wait past the threshold ring the helpers, fresh ones do not", "[engine][ready]") {
  ReadyStreams owner, helper;
  for (int i = 0; i < 2; ++i) owner.add_slot();
  owner.set_helpers({&helper}, 2'000'000);  // 2 ms
  owner.mark(0);
  CHECK_FALSE(helper.wait_for(std::chrono::microseconds(0)));  // just marked: the owner's turn
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  owner.mark(0);  // already marked, not yet taken for 3 ms: the helper is called
  CHECK(helper.wait_for(std::chrono::microseconds(0)));
  owner.mark(1);  // a new slot while the old mark still waits: called again
  CHECK(helper.wait_for(std::chrono::microseconds(0)));
  CHECK(taken(owner) == std::vector<std::uint32_t>{0, 1});
  owner.mark(1);  // taken since: waiting anew, not stuck
  CHECK_FALSE(helper.wait_for(std::chrono::microseconds(0)));
  CHECK(taken(owner) == std::vector<std::uint32_t>{1});
  owner.set_helpers({}, 0);  // stealing off: nobody is called
  owner.mark(0);
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  owner.mark(0);
  CHECK_FALSE(helper.wait_for(std::chrono::microseconds(0)));
}

TEST_CASE("ready streams: a mark given the time uses it instead of reading the clock", "[engine][ready]") {
  ReadyStreams owner, helper;
  for (int i = 0; i < 2; ++i) owner.add_slot();
  owner.set_helpers({&helper}, 2'000'000);  // 2 ms
  constexpr std::int64_t t0 = 5'000'000'000;  // any steady-clock value
  owner.mark(0, t0);
  CHECK(owner.pending_since_ns() == t0);
  owner.mark(1, t0 + 1'999'999);  // waited just under the threshold: the owner's turn
  CHECK_FALSE(helper.wait_for(std::chrono::microseconds(0)));
  owner.mark(1, t0 + 2'000'000);  // waited the threshold: the helper is called
  CHECK(helper.wait_for(std::chrono::microseconds(0)));
  CHECK(owner.pending_since_ns() == t0);  // still the first mark's time
  CHECK(taken(owner) == std::vector<std::uint32_t>{0, 1});
  CHECK(owner.pending_since_ns() == 0);
}

TEST_CASE("ready streams: an owner and a helper taking at once get each mark exactly once", "[engine][ready]") {
  constexpr int kSlots = 200, kRounds = 2000;
  ReadyStreams r;
  for (int i = 0; i < kSlots; ++i) r.add_slot();
  std::vector<std::atomic<int>> seen(kSlots);
  std::atomic<bool> done{false};
  auto taker = [&] {
    while (!done.load()) r.take([&](std::uint32_t slot) { seen[slot].fetch_add(1); });
    r.take([&](std::uint32_t slot) { seen[slot].fetch_add(1); });
  };
  std::thread owner(taker), helper(taker);
  std::vector<int> marked(kSlots, 0);
  // A lost mark would leave its slot waiting: give up after 10 s (the CHECKs below then fail).
  const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  auto wait_taken = [&](std::size_t slot) {
    while (seen[slot].load() < marked[slot] && std::chrono::steady_clock::now() < limit) std::this_thread::yield();
  };
  for (int round = 0; round < kRounds; ++round) {
    const auto slot = static_cast<std::size_t>((round * 37) % kSlots);
    wait_taken(slot);  // one mark at a time per slot, so every mark is one service
    r.mark(static_cast<std::uint32_t>(slot));
    ++marked[slot];
  }
  for (std::size_t i = 0; i < kSlots; ++i) wait_taken(i);
  done = true;
  r.ring();
  owner.join();
  helper.join();
  for (int i = 0; i < kSlots; ++i) CHECK(seen[static_cast<std::size_t>(i)].load() == marked[static_cast<std::size_t>(i)]);
}

TEST_CASE("ready streams: marks an owner has not reached in its pass stay takeable by a helper", "[engine][ready]") {
  // The owner stops inside its first service (the host took its CPU): the other marks of the
  // same word must not be hidden in its pass, or nobody can serve them until it resumes.
  ReadyStreams r;
  for (int i = 0; i < 64; ++i) r.add_slot();
  for (std::uint32_t slot : {3u, 7u, 40u, 63u}) r.mark(slot);
  std::atomic<bool> owner_holding{false}, release{false};
  std::vector<std::uint32_t> owner_took;
  std::thread owner([&] {
    r.take([&](std::uint32_t slot) {
      owner_took.push_back(slot);
      if (owner_took.size() == 1) {
        owner_holding = true;
        while (!release.load()) std::this_thread::yield();
      }
    });
  });
  while (!owner_holding.load()) std::this_thread::yield();
  const std::vector<std::uint32_t> helper_took = taken(r);
  release = true;
  owner.join();
  CHECK(owner_took == std::vector<std::uint32_t>{3});
  CHECK(helper_took == std::vector<std::uint32_t>{7, 40, 63});
}
