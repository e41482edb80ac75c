#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "runtime/audio/file_replay_source.h"
#include "support/corpus_utterance.h"
#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/spsc_audio_ring.h"
#include "runtime/rt/stream_clock.h"
#include "runtime/rt/wall_clock.h"

using namespace jali;
using namespace jali::audio;

namespace {

std::shared_ptr<const AudioClip> shared_corpus_clip(const char* name) {
  return std::make_shared<const AudioClip>(jali::test::corpus_clip(name));
}

std::shared_ptr<const AudioClip> ramp_clip(int rate, std::size_t n) {
  auto c = std::make_shared<AudioClip>();
  c->sample_rate = rate;
  c->source_channels = 1;
  c->samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) c->samples[i] = static_cast<float>(i % 1000) / 1000.0f;
  return c;
}

// Drains `ring` on this thread until the source finished and the ring is empty.
std::vector<float> drain(rt::SpscAudioRing& ring, const AudioSource& source, rt::StreamClock& clock) {
  std::vector<float> got;
  std::vector<float> buf(300);
  while (true) {
    const bool finished = source.finished();
    const rt::AudioChunk c = ring.pop(buf);
    if (c.frames == 0) {
      if (finished) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    const rt::ClockUpdate u = clock.observe(c.first_sample, c.frames, c.arrival_ns);
    got.insert(got.end(), buf.begin() + static_cast<long>(u.skip_frames), buf.begin() + static_cast<long>(c.frames));
  }
  return got;
}

}  // namespace

TEST_CASE("as-fast-as-possible replay with flow control delivers the file exactly, allocation-free",
          "[audio][replay]") {
  const auto clip = shared_corpus_clip("human_alsa_front_left");
  REQUIRE(clip->sample_rate == 48000);
  rt::SpscAudioRing ring(rt::ring_config_for(clip->sample_rate, 0.05, 128));  // 50 ms: far less than the file
  ReplayConfig cfg;
  cfg.block_frames = 128;
  cfg.pacing = Pacing::AsFastAsPossible;
  cfg.has_room = [&](std::size_t n) { return ring.capacity_frames() - ring.readable_frames() >= n; };
  FileReplaySource source(clip, cfg);
  CHECK(source.sample_rate() == 48000);

  rt::reset_realtime_counters();
  source.start([&](std::span<const float> mono, std::uint64_t first, std::int64_t arrival) {
    ring.try_push(mono, first, arrival);
  });
  rt::StreamClock clock(clip->sample_rate);
  const std::vector<float> got = drain(ring, source, clock);
  source.stop();
  const rt::RealtimeCounters rtc = rt::realtime_counters();

  CHECK(got == clip->samples);
  CHECK(ring.stats().dropped_blocks == 0);
  CHECK(clock.gap_count() == 0);
  CHECK(source.stats().frames == clip->samples.size());
  CHECK(source.stats().blocks == (clip->samples.size() + 127) / 128);
  CHECK(rtc.scopes == source.stats().blocks);  // every delivery ran inside a real-time scope
  CHECK(rtc.allocations == 0);
  CHECK(rtc.frees == 0);
  CHECK(rtc.locks == 0);
}

TEST_CASE("real-time replay delivers no block before a device could have captured it",
          "[audio][replay]") {
  const int rate = 16000;
  const auto clip = ramp_clip(rate, rate * 3 / 10);  // 0.3 s
  rt::SpscAudioRing ring(rt::ring_config_for(rate, 1.0, 160));
  ReplayConfig cfg;
  cfg.block_frames = 160;  // 10 ms
  FileReplaySource source(clip, cfg);

  std::vector<std::int64_t> arrivals;
  arrivals.reserve(64);
  const std::int64_t start_ns = rt::steady_now_ns();
  source.start([&](std::span<const float> mono, std::uint64_t first, std::int64_t arrival) {
    ring.try_push(mono, first, arrival);
  });
  rt::StreamClock clock(rate);
  std::vector<float> got;
  std::vector<float> buf(1000);
  while (true) {
    const bool finished = source.finished();
    const rt::AudioChunk c = ring.pop(buf);
    if (c.frames == 0) {
      if (finished) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    clock.observe(c.first_sample, c.frames, c.arrival_ns);
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<long>(c.frames));
    // Pacing contract: the block ending at sample e arrives no earlier than start + e / rate.
    const double due_ns = (c.first_sample + c.frames) * 1e9 / rate;
    arrivals.push_back(c.arrival_ns - start_ns - static_cast<std::int64_t>(due_ns));
  }
  source.stop();
  CHECK(got == clip->samples);
  REQUIRE(arrivals.size() == 30);
  for (const std::int64_t early : arrivals) CHECK(early >= 0);
  CHECK(clock.gap_count() == 0);
}

TEST_CASE("replay without flow control drops into a full ring and the clock sees gaps",
          "[audio][replay]") {
  const auto clip = ramp_clip(16000, 16000);
  rt::SpscAudioRing ring({256, 8});
  ReplayConfig cfg;
  cfg.block_frames = 64;
  cfg.pacing = Pacing::AsFastAsPossible;
  FileReplaySource source(clip, cfg);
  std::atomic<int> delivered{0};
  source.start([&](std::span<const float> mono, std::uint64_t first, std::int64_t arrival) {
    ring.try_push(mono, first, arrival);
    delivered.fetch_add(1);
  });
  source.wait_until_finished();  // nobody reads: the ring fills after 4 blocks
  source.stop();
  CHECK(delivered.load() == 250);
  CHECK(ring.stats().pushed_blocks == 4);
  CHECK(ring.stats().dropped_blocks == 246);
  rt::StreamClock clock(16000);
  std::vector<float> buf(64);
  for (rt::AudioChunk c = ring.pop(buf); c.frames > 0; c = ring.pop(buf))
    clock.observe(c.first_sample, c.frames, c.arrival_ns);
  CHECK(clock.next_sample() == 256);
}

TEST_CASE("replay stops promptly and joins its thread", "[audio][replay]") {
  const auto clip = ramp_clip(16000, 16000 * 60);  // a minute: must not have to play it out
  FileReplaySource source(clip, ReplayConfig{});
  std::atomic<std::uint64_t> frames{0};
  source.start([&](std::span<const float> mono, std::uint64_t, std::int64_t) { frames += mono.size(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  source.stop();
  const std::uint64_t at_stop = frames.load();
  CHECK(at_stop > 0);
  CHECK(at_stop < 16000);  // well under a second of a minute-long file
  CHECK(source.finished());
  source.wait_until_finished();  // returns at once after stop
  CHECK(frames.load() == at_stop);  // no callback after stop() returned
  CHECK_THROWS(source.start([](std::span<const float>, std::uint64_t, std::int64_t) {}));
}

TEST_CASE("replay refuses bad configuration", "[audio][replay]") {
  CHECK_THROWS_AS(FileReplaySource(nullptr, ReplayConfig{}), std::invalid_argument);
  auto no_rate = std::make_shared<AudioClip>();
  CHECK_THROWS_AS(FileReplaySource(no_rate, ReplayConfig{}), std::invalid_argument);
  ReplayConfig zero;
  zero.block_frames = 0;
  CHECK_THROWS_AS(FileReplaySource(ramp_clip(16000, 10), zero), std::invalid_argument);
  FileReplaySource never_started(ramp_clip(16000, 10), ReplayConfig{});
  never_started.stop();
  never_started.wait_until_finished();  // must not hang
  CHECK(never_started.finished());
}
