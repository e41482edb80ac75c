#include <catch2/catch.hpp>

#include <stdexcept>

#include "runtime/rt/stream_clock.h"

using jali::MediaTime;
using jali::rt::ClockUpdate;
using jali::rt::StreamClock;

TEST_CASE("media time is the sample counter over the rate", "[rt][clock]") {
  StreamClock clock(16000);
  CHECK(clock.media_time(0).seconds == 0.0);
  CHECK(clock.media_time(16000).seconds == 1.0);
  CHECK(clock.media_time(8).seconds == Approx(0.0005));
  CHECK(clock.sample_at(MediaTime{0.5}) == 8000);
  CHECK(clock.sample_at(MediaTime{0.50003}) == 8000);  // floor: the sample containing t
  CHECK(clock.sample_at(MediaTime{-1.0}) == 0);
  CHECK_THROWS_AS(StreamClock(0), std::invalid_argument);
  CHECK_THROWS_AS(StreamClock(-48000), std::invalid_argument);
}

TEST_CASE("gaps advance media time and are counted, never shifting later audio", "[rt][clock]") {
  StreamClock clock(48000);
  ClockUpdate u = clock.observe(0, 256, 0);
  CHECK(u.gap_frames == 0);
  CHECK(clock.next_sample() == 256);
  u = clock.observe(256, 256, 0);
  CHECK(u.gap_frames == 0);
  u = clock.observe(1024, 256, 0);  // 512 samples lost (an xrun or a dropped block)
  CHECK(u.gap_frames == 512);
  CHECK(clock.next_sample() == 1280);
  CHECK(clock.now().seconds == Approx(1280.0 / 48000));
  u = clock.observe(1280, 100, 0);
  CHECK(u.gap_frames == 0);
  CHECK(clock.gap_count() == 1);
  CHECK(clock.gap_frames() == 512);
}

TEST_CASE("repeated audio never moves time backwards", "[rt][clock]") {
  StreamClock clock(48000);
  clock.observe(0, 100, 0);
  ClockUpdate u = clock.observe(60, 100, 0);  // 40 samples already seen
  CHECK(u.skip_frames == 40);
  CHECK(u.gap_frames == 0);
  CHECK(clock.next_sample() == 160);
  u = clock.observe(10, 20, 0);  // entirely old
  CHECK(u.skip_frames == 20);
  CHECK(clock.next_sample() == 160);
  CHECK(clock.overlap_count() == 2);
  CHECK(clock.overlap_frames() == 60);
}

TEST_CASE("wall mapping follows the least-delayed arrival", "[rt][clock]") {
  StreamClock clock(1000);  // 1 sample = 1 ms
  CHECK_FALSE(clock.has_wall_mapping());
  const std::int64_t t0 = 5'000'000'000;  // steady clock of sample 0
  // Blocks of 10 samples; the ideal arrival is when the last sample exists: t0 + 10 ms * (k+1).
  const std::int64_t jitter_ns[] = {3'000'000, 0, 1'000'000, 2'500'000, 0, 700'000};
  for (int k = 0; k < 6; ++k)
    clock.observe(10 * k, 10, t0 + 10'000'000LL * (k + 1) + jitter_ns[k]);
  REQUIRE(clock.has_wall_mapping());
  // The least-delayed block (jitter 0) defines the mapping, plus the drift creep since then
  // (100 ppm of 40 ms = 4 us) — well below a sample.
  CHECK(std::abs(clock.wall_ns(MediaTime{0.0}) - t0) <= 5'000);
  CHECK(std::abs(clock.wall_ns(MediaTime{1.0}) - (t0 + 1'000'000'000)) <= 5'000);
  CHECK(std::abs(clock.last_lateness_ns() - 700'000) <= 5'000);
  CHECK(clock.media_at_wall(t0 + 250'000'000).seconds == Approx(0.25).margin(1e-5));
}

TEST_CASE("wall mapping tracks a device clock that runs slow by 50 ppm", "[rt][clock]") {
  StreamClock clock(48000);
  const double ns_per_sample = 1e9 / 48000 * (1.0 + 50e-6);  // samples arrive 50 ppm late
  const std::int64_t t0 = 1'000'000'000;
  std::int64_t last_error = 0;
  for (std::uint64_t k = 0; k < 48000 * 600 / 256; ++k) {  // ten minutes of 256-frame blocks
    const std::uint64_t end = (k + 1) * 256;
    const auto arrival = t0 + static_cast<std::int64_t>(end * ns_per_sample);
    clock.observe(k * 256, 256, arrival);
    last_error = arrival - clock.wall_ns(clock.now());
  }
  // Without the creep the estimate would lag by 50 ppm × 600 s = 30 ms; with it, it follows.
  CHECK(std::abs(last_error) < 1'000'000);
}
