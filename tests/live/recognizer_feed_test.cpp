// speech::RecognizerFeed: the recognizer on its own thread behind an SPSC ring, as `jali live`
// runs it. Fed in real time (paced like a device), it must push exactly the events the offline
// recognition of the same audio in the same blocks gives (the decoder sees the same blocks in
// the same order, whatever the thread timing), each with release sample = its availability.
// Gaps in first_sample are decoded as silence; a full ring drops and counts.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "support/pocketsphinx_test_corpus.h"
#include "runtime/live/recognizer_feed.h"

using namespace jali;
using namespace jali::speech;

namespace {

struct Pushed {
  PhonemeEvent event;
  std::uint64_t release = 0;
};

// Collects what the feed pushes (on the feed thread).
struct Collector {
  std::mutex mutex;
  std::vector<Pushed> events;
  RecognizedEventSink sink() {
    return [this](const PhonemeEvent& e, std::uint64_t release) {
      std::lock_guard<std::mutex> lock(mutex);
      events.push_back({e, release});
      return true;
    };
  }
};

}  // namespace

TEST_CASE("recognizer feed, paced in real time, pushes the offline recognition's events", "[speech][recognizer][feed]") {
  const AudioClip clip = jali::test::corpus_clip("flite_slt_fricative");
  const std::size_t block = 256;
  std::vector<TimedPhonemeEvent> offline;
  recognize_clip(clip, RecognizerConfig{}, block, &offline);
  REQUIRE(offline.size() > 5);

  RecognizerFeedConfig config;
  config.recognizer.sample_rate = clip.sample_rate;
  Collector got;
  RecognizerFeed feed(config, got.sink());
  feed.start();
  // A device: block j is delivered when its last sample would have been recorded.
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t first_event_block_at = 0;
  for (std::size_t at = 0; at < clip.samples.size(); at += block) {
    const std::size_t n = std::min(block, clip.samples.size() - at);
    std::this_thread::sleep_until(t0 + std::chrono::duration<double>(static_cast<double>(at + n) / clip.sample_rate));
    feed.push_audio(std::span<const float>(clip.samples).subspan(at, n), at);
    std::lock_guard<std::mutex> lock(got.mutex);
    if (first_event_block_at == 0 && !got.events.empty()) first_event_block_at = at + n;
  }
  const std::size_t live_before_finish = [&] {
    std::lock_guard<std::mutex> lock(got.mutex);
    return got.events.size();
  }();
  feed.finish();
  const RecognizerFeedStats st = feed.stats();

  std::printf("\nrecognizer feed (paced, %zu-sample blocks, %s): %llu events (%zu before finish()), lag p50 %.0f ms, "
              "p99 %.0f ms, first event pushed while audio up to %.3f s was delivered\n",
              block, "flite_slt_fricative", static_cast<unsigned long long>(st.events), live_before_finish,
              st.lag_p50_ms, st.lag_p99_ms, static_cast<double>(first_event_block_at) / clip.sample_rate);
  REQUIRE(got.events.size() == offline.size());
  for (std::size_t i = 0; i < offline.size(); ++i) {
    INFO("event " << i);
    CHECK(got.events[i].event.phoneme == offline[i].event.phoneme);
    CHECK(got.events[i].event.start == offline[i].event.start);
    CHECK(got.events[i].event.end == offline[i].event.end);
    CHECK(got.events[i].release == static_cast<std::uint64_t>(std::llround(offline[i].available.seconds * clip.sample_rate)));
  }
  // Events flowed while the audio did (not all at the end), and nothing was lost on the way.
  CHECK(live_before_finish > offline.size() / 2);
  CHECK(st.events == offline.size());
  CHECK(st.dropped_samples == 0);
  CHECK(st.gap_samples == 0);
  CHECK(st.events_refused == 0);
  CHECK(st.error.empty());
  CHECK(st.audio_seconds == Approx(clip.duration_seconds()).margin(1e-9));
  CHECK(st.lag_p50_ms > 0.0);
  CHECK(st.lag_p99_ms >= st.lag_p50_ms);
}

TEST_CASE("recognizer feed decodes a jump in first_sample as silence: later events keep their place",
          "[speech][recognizer][feed]") {
  const AudioClip clip = jali::test::corpus_clip("espeak_bilabial");
  RecognizerFeedConfig config;
  config.recognizer.sample_rate = clip.sample_rate;
  Collector got;
  RecognizerFeed feed(config, got.sink());
  feed.start();
  const std::size_t half = clip.samples.size() / 2, gap = static_cast<std::size_t>(clip.sample_rate);  // 1 s lost
  const std::span<const float> all(clip.samples);
  for (std::size_t at = 0; at < half; at += 256) feed.push_audio(all.subspan(at, std::min<std::size_t>(256, half - at)), at);
  for (std::size_t at = half; at < all.size(); at += 256)
    feed.push_audio(all.subspan(at, std::min<std::size_t>(256, all.size() - at)), at + gap);
  feed.finish();
  const auto st = feed.stats();
  CHECK(st.gap_samples == gap);
  CHECK(st.dropped_samples == 0);
  REQUIRE_FALSE(got.events.empty());
  // Contiguous from 0 to the end of the stream's time line, gap included.
  CHECK(got.events.front().event.start.seconds == 0.0);
  for (std::size_t i = 1; i < got.events.size(); ++i) CHECK(got.events[i].event.start == got.events[i - 1].event.end);
  CHECK(got.events.back().event.end.seconds ==
        Approx(static_cast<double>(clip.samples.size() + gap) / clip.sample_rate).margin(1e-9));
  // The gap is silence: some pause event covers its middle.
  const double mid = (static_cast<double>(half) + gap / 2.0) / clip.sample_rate;
  bool pause_in_gap = false;
  for (const auto& p : got.events)
    if (p.event.start.seconds <= mid && mid < p.event.end.seconds) pause_in_gap = p.event.phoneme == Phoneme::Silence;
  CHECK(pause_in_gap);
}

TEST_CASE("recognizer feed: a full ring drops whole blocks and counts them, stop() abandons", "[speech][recognizer][feed]") {
  const AudioClip clip = jali::test::corpus_clip("espeak_bilabial");
  RecognizerFeedConfig config;
  config.recognizer.sample_rate = clip.sample_rate;
  config.ring_seconds = 0.1;  // the thread is not started yet: only ~0.1 s fits
  Collector got;
  RecognizerFeed feed(config, got.sink());
  const std::span<const float> all(clip.samples);
  std::uint64_t offered = 0;
  for (std::size_t at = 0; at < all.size(); at += 256) {
    const auto b = all.subspan(at, std::min<std::size_t>(256, all.size() - at));
    feed.push_audio(b, at);
    offered += b.size();
  }
  const auto before = feed.stats();
  CHECK(before.dropped_samples > 0);
  CHECK(before.dropped_samples < offered);
  feed.start();
  feed.finish();
  const auto st = feed.stats();
  // What fitted was decoded, the rest is neither decoded nor invented.
  CHECK(st.audio_seconds == Approx(static_cast<double>(offered - st.dropped_samples) / clip.sample_rate).margin(1e-9));
  CHECK(st.error.empty());

  RecognizerFeed abandoned(config, got.sink());
  abandoned.start();
  abandoned.stop();
  abandoned.stop();  // idempotent
  CHECK(abandoned.stats().events == 0);
}

TEST_CASE("recognizer feed refuses a stream of another rate and a missing sink", "[speech][recognizer][feed]") {
  RecognizerFeedConfig config;
  config.recognizer.sample_rate = 16000;
  CHECK_THROWS_AS(RecognizerFeed(config, RecognizedEventSink{}), std::invalid_argument);
}
