#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/spsc_audio_ring.h"
#include "runtime/rt/stream_clock.h"

using namespace jali::rt;

namespace {

// Sample value that encodes its stream index exactly in a float (24-bit mantissa).
float pattern(std::uint64_t index) { return static_cast<float>(index % (1u << 23)) - 4096.0f; }

std::vector<float> block_of(std::uint64_t first, std::size_t n) {
  std::vector<float> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = pattern(first + i);
  return b;
}

}  // namespace

TEST_CASE("ring capacity comes from rate x budget", "[rt][ring]") {
  const AudioRingConfig c = ring_config_for(48000, 0.5, 64);
  CHECK(c.capacity_frames == 24000);
  CHECK(c.max_blocks == 24000 / 64 + 1);  // 375 blocks of 64, +1 for a partly read block
  SpscAudioRing ring(c);
  CHECK(ring.capacity_frames() == 32768);  // rounded up to a power of two
  CHECK(ring.max_blocks() == 512);
  CHECK_THROWS_AS(ring_config_for(0, 0.5, 64), std::invalid_argument);
  CHECK_THROWS_AS(ring_config_for(48000, 0.0, 64), std::invalid_argument);
  CHECK_THROWS_AS(ring_config_for(48000, 0.5, 0), std::invalid_argument);
  CHECK_THROWS_AS(SpscAudioRing(AudioRingConfig{0, 4}), std::invalid_argument);
}

TEST_CASE("ring keeps blocks in order with their index and arrival time", "[rt][ring]") {
  SpscAudioRing ring({64, 8});
  const auto a = block_of(0, 10);
  const auto b = block_of(10, 5);
  REQUIRE(ring.try_push(a, 0, 111));
  REQUIRE(ring.try_push(b, 10, 222));
  CHECK(ring.readable_frames() == 15);

  std::vector<float> out(4);
  AudioChunk c = ring.pop(out);  // first 4 of block a
  CHECK(c.frames == 4);
  CHECK(c.first_sample == 0);
  CHECK(c.arrival_ns == 111);
  CHECK_FALSE(c.block_end);
  CHECK(out == std::vector<float>(a.begin(), a.begin() + 4));

  std::vector<float> big(100);
  c = ring.pop(big);  // the rest of a, never across into b
  CHECK(c.frames == 6);
  CHECK(c.first_sample == 4);
  CHECK(c.block_end);
  CHECK(std::vector<float>(big.begin(), big.begin() + 6) == std::vector<float>(a.begin() + 4, a.end()));

  c = ring.pop(big);
  CHECK(c.frames == 5);
  CHECK(c.first_sample == 10);
  CHECK(c.arrival_ns == 222);
  CHECK(std::vector<float>(big.begin(), big.begin() + 5) == b);

  c = ring.pop(big);
  CHECK(c.frames == 0);
  CHECK(ring.readable_frames() == 0);
  CHECK(ring.try_push({}, 99, 0));  // empty block: accepted, nothing stored
  CHECK(ring.pop(big).frames == 0);
}

TEST_CASE("a full ring drops whole blocks and counts them", "[rt][ring]") {
  SpscAudioRing ring({16, 4});
  REQUIRE(ring.try_push(block_of(0, 10), 0, 0));
  CHECK_FALSE(ring.try_push(block_of(10, 7), 10, 0));  // 10 + 7 > 16 samples
  REQUIRE(ring.try_push(block_of(17, 6), 17, 0));      // fits exactly
  CHECK_FALSE(ring.try_push(block_of(23, 100), 23, 0));  // larger than the ring
  AudioRingStats s = ring.stats();
  CHECK(s.pushed_blocks == 2);
  CHECK(s.pushed_frames == 16);
  CHECK(s.dropped_blocks == 2);
  CHECK(s.dropped_frames == 107);

  // Header limit: 4 blocks at most even when samples would fit.
  SpscAudioRing few({64, 4});
  for (int i = 0; i < 4; ++i) REQUIRE(few.try_push(block_of(i, 1), i, 0));
  CHECK_FALSE(few.try_push(block_of(4, 1), 4, 0));
  CHECK(few.stats().dropped_blocks == 1);

  // What was kept is intact, and the dropped block shows as a gap to the stream clock.
  std::vector<float> out(64);
  StreamClock clock(48000);
  AudioChunk c = ring.pop(out);
  CHECK(clock.observe(c.first_sample, c.frames, c.arrival_ns).gap_frames == 0);
  c = ring.pop(out);
  CHECK(c.first_sample == 17);
  CHECK(std::vector<float>(out.begin(), out.begin() + 6) == block_of(17, 6));
  CHECK(clock.observe(c.first_sample, c.frames, c.arrival_ns).gap_frames == 7);
}

TEST_CASE("ring wraps around its storage without corrupting samples", "[rt][ring]") {
  SpscAudioRing ring({32, 8});
  std::vector<float> out(32);
  std::uint64_t next = 0;
  std::uint64_t expect = 0;
  for (int round = 0; round < 500; ++round) {
    const std::size_t n = 1 + static_cast<std::size_t>(round * 7 % 13);  // 1..13, crosses the end
    REQUIRE(ring.try_push(block_of(next, n), next, round));
    next += n;
    while (true) {
      const std::size_t want = 1 + static_cast<std::size_t>(round % 5);
      const AudioChunk c = ring.pop(std::span<float>(out.data(), want));
      if (c.frames == 0) break;
      REQUIRE(c.first_sample == expect);
      for (std::size_t i = 0; i < c.frames; ++i) REQUIRE(out[i] == pattern(expect + i));
      expect += c.frames;
    }
  }
  CHECK(expect == next);
}

TEST_CASE("ring under two threads: every sample arrives once, in order, or is counted as dropped",
          "[rt][ring][threaded]") {
  SpscAudioRing ring(ring_config_for(48000, 0.01, 32));  // small: 480 samples, forces drops
  constexpr std::uint64_t kTotal = 2'000'000;
  std::atomic<bool> done{false};
  RealtimeCounters producer_counters;

  reset_realtime_counters();
  std::thread producer([&] {
    std::vector<float> block(97);
    std::uint64_t first = 0;
    std::size_t n = 1;
    while (first < kTotal) {
      n = 1 + (n * 31 + 7) % 97;  // 1..97 frames, irregular like a jittery driver
      for (std::size_t i = 0; i < n; ++i) block[i] = pattern(first + i);
      {
        RealtimeScope rt;
        ring.try_push(std::span<const float>(block.data(), n), first, static_cast<std::int64_t>(first));
      }
      first += n;
    }
    done.store(true, std::memory_order_release);
  });

  std::vector<float> out(61);
  StreamClock clock(48000);
  std::uint64_t received = 0;
  bool ordered = true;
  bool intact = true;
  while (true) {
    const bool finished = done.load(std::memory_order_acquire);
    const AudioChunk c = ring.pop(out);
    if (c.frames == 0) {
      if (finished) break;
      std::this_thread::yield();
      continue;
    }
    const ClockUpdate u = clock.observe(c.first_sample, c.frames, c.arrival_ns);
    ordered = ordered && u.skip_frames == 0;
    for (std::size_t i = 0; i < c.frames; ++i) intact = intact && out[i] == pattern(c.first_sample + i);
    received += c.frames;
  }
  producer.join();
  producer_counters = realtime_counters();

  const AudioRingStats s = ring.stats();
  CHECK(ordered);
  CHECK(intact);
  CHECK(s.pushed_frames == received);
  CHECK(s.pushed_frames + s.dropped_frames >= kTotal);
  // Every dropped block is a gap the clock saw, unless it was at the very end of the stream.
  CHECK(clock.gap_frames() <= s.dropped_frames);
  CHECK(clock.next_sample() + (s.dropped_frames - clock.gap_frames()) == s.pushed_frames + s.dropped_frames);
  // The producer's pushes allocated and locked nothing.
  CHECK(producer_counters.scopes > 1000);
  CHECK(producer_counters.allocations == 0);
  CHECK(producer_counters.frees == 0);
  CHECK(producer_counters.locks == 0);
}
