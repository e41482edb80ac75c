// Faults: audio gaps, bursts of late / out-of-order / duplicate phonemes, a stalled sink and
// overflowing queues. Each shows the counters move and the output stay valid (consecutive
// frames, finite values within 0..1, frames over the whole media time).
#include <catch2/catch.hpp>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "support/engine_test_support.h"
#include "runtime/rt/wall_clock.h"

using namespace jali;
using namespace jali::test;

namespace {

engine::StreamConfig config_for(const Utterance& u, double latency = 0.04) {
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = u.clip.sample_rate;
  sc.pipeline.latency = latency;
  return sc;
}

// Frames of a stream of `seconds` media time: every k with k / fps < seconds (a frame needs
// its audio, VoicePipeline::pull_frames).
std::size_t frames_for(double seconds, double fps = 60.0) {
  std::size_t k = 0;
  while (static_cast<double>(k) / fps < seconds) ++k;
  return k;
}

void require_valid(const sinks::StreamCheck& c) {
  CHECK(c.frames > 0);
  CHECK(c.index_breaks == 0);
  CHECK(c.invalid_values == 0);
}

class StallingSink final : public sinks::FrameSink {
 public:
  void write(std::span<const Frame> frames) override {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return released_; });
    inner.write(frames);
  }
  void close() override { inner.close(); }
  void release() {
    std::lock_guard lock(m_);
    released_ = true;
    cv_.notify_all();
  }
  sinks::MemorySink inner;

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool released_ = false;
};

}  // namespace

TEST_CASE("audio gaps advance media time, are counted, and never shift later phonemes", "[engine][fault]") {
  const Utterance u = load_utterance("espeak_loud_emphatic");
  const int rate = u.clip.sample_rate;
  // Reference: the same audio with the lost stretches zeroed (a gap is analysed as silence).
  const std::size_t block = 256;
  std::vector<float> zeroed = u.clip.samples;
  std::vector<bool> lost_block;
  for (std::size_t b = 0; b * block < zeroed.size(); ++b) lost_block.push_back(b % 37 == 5 || b % 37 == 6);
  lost_block.back() = false;  // a loss at the very end would be no gap: nothing follows it
  for (std::size_t b = 0; b < lost_block.size(); ++b)
    if (lost_block[b])
      for (std::size_t i = b * block; i < std::min(zeroed.size(), (b + 1) * block); ++i) zeroed[i] = 0.0f;

  auto run = [&](bool with_gaps, const std::vector<float>& audio) {
    // Sinks first: the engine's destructor drains into them.
    sinks::MemorySink sink;
    engine::Engine e;
    const auto id = e.add_stream(config_for(u, 0.3));
    e.add_sink(sink);
    e.start();
    auto& in = e.input(id);
    std::size_t next = 0;
    for (std::size_t b = 0; b * block < audio.size(); ++b) {
      const std::size_t pos = b * block, n = std::min(block, audio.size() - pos);
      while (next < u.speech.phonemes.size() && u.speech.phonemes[next].end.seconds * rate < double(pos + n))
        in.push_phoneme(u.speech.phonemes[next], static_cast<std::uint64_t>(std::llround(u.speech.phonemes[next].end.seconds * rate))), ++next;
      if (!(with_gaps && lost_block[b]))  // a lost block: the next one's first_sample jumps
        in.push_audio(std::span<const float>(audio).subspan(pos, n), pos, rt::steady_now_ns());
      while (in.in_flight_frames() > 8 * block) std::this_thread::yield();
    }
    while (next < u.speech.phonemes.size()) in.push_phoneme(u.speech.phonemes[next++], 0);
    in.end_of_input(rt::steady_now_ns());
    REQUIRE(e.wait_finished(std::chrono::seconds(30)));
    e.stop();
    return std::make_pair(sink.frames(0), e.stats().streams[0]);
  };
  const auto [gapped, stats] = run(true, u.clip.samples);
  const auto [reference, ref_stats] = run(false, zeroed);
  std::size_t lost = 0;
  for (bool l : lost_block) lost += l;
  CHECK(stats.gaps > 0);
  CHECK(stats.gap_frames == lost * block);
  CHECK(ref_stats.gaps == 0);
  REQUIRE(gapped.size() == reference.size());     // media time kept its length
  CHECK(gapped.size() == frames_for(u.clip.duration_seconds()) );
  CHECK(max_abs_diff(gapped, reference) <= 1e-6);  // phonemes kept their place
}

TEST_CASE("bursts of late, out-of-order and duplicate phonemes are counted, and the output stays valid",
          "[engine][fault]") {
  const Utterance u = load_utterance("flite_slt_fricative");
  const int rate = u.clip.sample_rate;
  // Sinks first: the engine's destructor drains into them.
  sinks::MemorySink sink;
  engine::Engine e;
  const auto id = e.add_stream(config_for(u, 0.02));
  e.add_sink(sink);
  e.start();
  auto& in = e.input(id);
  const auto& ph = u.speech.phonemes;
  const std::size_t half = ph.size() / 2;
  const std::size_t block = 128;
  const std::size_t half_samples = static_cast<std::size_t>(ph[half].start.seconds * rate);
  // The first half of the phonemes on time, each twice (a duplicate burst from a retrying
  // source) and the first few again out of order.
  for (std::size_t i = 0; i < half; ++i) {
    in.push_phoneme(ph[i]);
    in.push_phoneme(ph[i]);
  }
  for (std::size_t i = 3; i-- > 0;) in.push_phoneme(ph[i]);
  // Audio up to well past the second half's start: those phonemes will be late.
  const std::size_t late_point = std::min(u.clip.samples.size(), half_samples + rate / 2);
  for (std::size_t pos = 0; pos < late_point; pos += block) {
    in.push_audio(std::span<const float>(u.clip.samples).subspan(pos, std::min(block, late_point - pos)), pos,
                  rt::steady_now_ns());
    while (in.in_flight_frames() > 8 * block) std::this_thread::yield();
  }
  while (in.in_flight_frames() > 0) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // The late burst: the second half at once.
  for (std::size_t i = half; i < ph.size(); ++i) in.push_phoneme(ph[i]);
  for (std::size_t pos = late_point; pos < u.clip.samples.size(); pos += block) {
    in.push_audio(std::span<const float>(u.clip.samples).subspan(pos, std::min(block, u.clip.samples.size() - pos)),
                  pos, rt::steady_now_ns());
    while (in.in_flight_frames() > 8 * block) std::this_thread::yield();
  }
  in.end_of_input(rt::steady_now_ns());
  REQUIRE(e.wait_finished(std::chrono::seconds(30)));
  e.stop();
  const auto s = e.stats().streams[0];
  CHECK(s.phonemes_queued == 2 * half + 3 + (ph.size() - half));
  CHECK(s.phonemes_rejected >= half + 3);  // every duplicate and every out-of-order event
  CHECK(s.phonemes_late > 0);
  CHECK(s.phonemes_accepted >= ph.size() - 1);
  require_valid(sink.check(0));
  CHECK(sink.check(0).frames == frames_for(u.clip.duration_seconds()));
  std::printf("\nphoneme burst: %llu queued, %llu accepted, %llu rejected, %llu late; max frame step %.3f\n",
              static_cast<unsigned long long>(s.phonemes_queued), static_cast<unsigned long long>(s.phonemes_accepted),
              static_cast<unsigned long long>(s.phonemes_rejected), static_cast<unsigned long long>(s.phonemes_late),
              sink.check(0).max_step);
}

TEST_CASE("the exit line says what late phonemes are when there are any", "[engine][fault]") {
  engine::StreamStats s;
  s.phonemes_accepted = 22;
  s.phonemes_late = 19;
  const std::string late = engine::format_stats_line(s);
  CHECK(late.find("22 accepted, 0 rejected, 19 late (arrived after frames they shape were released; "
                  "a longer look-ahead leaves fewer)") != std::string::npos);
  s.phonemes_late = 0;
  const std::string none = engine::format_stats_line(s);
  CHECK(none.find("0 rejected, 0 late") != std::string::npos);
  CHECK(none.find("arrived after") == std::string::npos);
}

TEST_CASE("a stalled sink loses its own frames (counted), other sinks and the deadline are unaffected",
          "[engine][fault]") {
  const Utterance u = load_utterance("festival_kal_bilabial");
  engine::EngineConfig ec;
  ec.sink_queue_seconds = 0.5;  // 1024 frames at least: a stall beyond that overflows
  // Sinks first: the engine's destructor drains into them.
  sinks::MemorySink healthy;
  StallingSink stalled;
  engine::Engine e(ec);
  std::vector<engine::ReplayStream> replay;
  e.add_sink(stalled);
  e.add_sink(healthy);
  const Utterance longer = repeat_utterance(u, 12);  // ~33 s, 2000 frames per stream
  for (int i = 0; i < 2; ++i) {
    const auto id = e.add_stream(config_for(longer));
    replay.push_back(aligned_replay(e.input(id), longer));
  }
  engine::ReplayFeeder feeder(std::move(replay), {});
  e.start();
  feeder.start();
  feeder.join();
  REQUIRE(e.wait_finished(std::chrono::seconds(60)));
  const auto before_release = e.stats();
  stalled.release();
  e.stop();
  const auto total = before_release.total();
  const std::size_t expected = frames_for(longer.clip.duration_seconds());
  CHECK(total.frames == 2 * expected);
  CHECK(total.frames_dropped > 0);
  CHECK(e.sink_dropped_frames()[0] == total.frames_dropped);
  CHECK(e.sink_dropped_frames()[1] == 0);
  for (std::uint32_t s : {0u, 1u}) {
    require_valid(healthy.check(s));
    CHECK(healthy.check(s).frames == expected);
    // The stalled sink got a prefix of each stream, valid and in order, then nothing.
    CHECK(stalled.inner.check(s).frames < expected);
    CHECK(stalled.inner.check(s).index_breaks == 0);
    CHECK(stalled.inner.check(s).invalid_values == 0);
  }
  CHECK(stalled.inner.total_frames() + total.frames_dropped == total.frames);
}

TEST_CASE("overflowing queues drop and count, and the stream goes on", "[engine][fault]") {
  const Utterance u = load_utterance("espeak_bilabial");
  // Sinks first: the engine's destructor drains into them.
  sinks::MemorySink sink;
  engine::Engine e;
  engine::StreamConfig sc = config_for(u);
  sc.phoneme_capacity = 8;
  sc.ring_seconds = 0.25;
  const auto id = e.add_stream(sc);
  e.add_sink(sink);
  auto& in = e.input(id);
  // Before start() nothing is consumed: the whole file and every phoneme arrive as one burst.
  for (const auto& p : u.speech.phonemes) in.push_phoneme(p);
  const std::size_t block = 256;
  std::size_t accepted_blocks = 0, blocks = 0;
  for (std::size_t pos = 0; pos < u.clip.samples.size(); pos += block, ++blocks)
    accepted_blocks += in.push_audio(
        std::span<const float>(u.clip.samples).subspan(pos, std::min(block, u.clip.samples.size() - pos)), pos,
        rt::steady_now_ns());
  in.end_of_input(rt::steady_now_ns());
  e.start();
  REQUIRE(e.wait_finished(std::chrono::seconds(30)));
  e.stop();
  const auto s = e.stats().streams[0];
  CHECK(s.phonemes_queued == 8);
  CHECK(s.phonemes_dropped == u.speech.phonemes.size() - 8);
  CHECK(s.audio_blocks == accepted_blocks);
  CHECK(s.audio_blocks_dropped == blocks - accepted_blocks);
  CHECK(s.audio_blocks_dropped > 0);
  // Only the ring's worth of audio arrived; what did is valid, in order, at its media time.
  require_valid(sink.check(0));
  const auto& frames = sink.frames(0);
  REQUIRE(!frames.empty());
  CHECK(frames.back().t.seconds <= static_cast<double>(accepted_blocks * block) / u.clip.sample_rate + 0.02);
}
