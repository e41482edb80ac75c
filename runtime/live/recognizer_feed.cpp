#include "runtime/live/recognizer_feed.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "runtime/speech/pocketsphinx_scoring.h"

namespace jali::speech {

namespace {

constexpr std::size_t kChunkFrames = 4096;    // the most the feed thread takes from the ring at once
constexpr std::size_t kSilenceFrames = 4096;  // gaps are decoded in pieces of this size

RecognizedEventSink stream_sink(engine::StreamInput& stream) {
  return [&stream](const PhonemeEvent& e, std::uint64_t release) { return stream.push_phoneme(e, release); };
}

}  // namespace

RecognizerFeed::RecognizerFeed(const RecognizerFeedConfig& config, engine::StreamInput& stream)
    : RecognizerFeed(config, stream_sink(stream)) {
  tentative_sink_ = [&stream](const PhonemeEvent& e, bool first, std::uint64_t release) {
    return stream.push_tentative(e, first, release);
  };
  if (stream.sample_rate() != config.recognizer.sample_rate)
    throw std::invalid_argument("recognizer feed: the recognizer's sample rate differs from the stream's");
}

RecognizerFeed::RecognizerFeed(const RecognizerFeedConfig& config, RecognizedEventSink sink)
    : recognizer_(config.recognizer),
      sink_(std::move(sink)),
      ring_(rt::ring_config_for(config.recognizer.sample_rate, config.ring_seconds, config.min_block_frames)),
      sample_rate_(config.recognizer.sample_rate),
      chunk_(kChunkFrames),
      silence_(kSilenceFrames, 0.0f) {
  if (!sink_) throw std::invalid_argument("recognizer feed: no event sink");
}

RecognizerFeed::~RecognizerFeed() { stop(); }

void RecognizerFeed::push_audio(std::span<const float> mono, std::uint64_t first_sample) noexcept {
  // Arrival time is not needed by the recognizer (its lag is in media time).
  if (ring_.try_push(mono, first_sample, 0)) wakeup_.ring();
}

void RecognizerFeed::start() {
  if (thread_.joinable()) throw std::logic_error("recognizer feed: already started");
  thread_ = std::thread([this] { run(); });
}

void RecognizerFeed::finish() noexcept {
  finishing_.store(true, std::memory_order_release);
  wakeup_.ring();
  if (thread_.joinable()) thread_.join();
}

void RecognizerFeed::stop() noexcept {
  abort_.store(true, std::memory_order_release);
  wakeup_.ring();
  if (thread_.joinable()) thread_.join();
}

void RecognizerFeed::emit_pending() {
  pending_.clear();
  recognizer_.pop_events(pending_);
  for (const TimedPhonemeEvent& t : pending_) {
    const auto release = static_cast<std::uint64_t>(std::llround(t.available.seconds * sample_rate_));
    if (t.tentative) {
      if (tentative_sink_) tentative_sink_(t.event, t.first, release);
      continue;
    }
    events_.fetch_add(1, std::memory_order_relaxed);
    if (!sink_(t.event, release)) refused_.fetch_add(1, std::memory_order_relaxed);
    std::lock_guard<std::mutex> lock(lag_mutex_);
    lags_ms_.push_back(1000.0 * (t.available - t.event.end));
  }
}

void RecognizerFeed::decode(std::span<const float> samples) {
  recognizer_.process(samples);
  next_sample_ += samples.size();
  decoded_samples_.store(next_sample_, std::memory_order_relaxed);
  emit_pending();
}

void RecognizerFeed::run() noexcept {
  try {
    while (!abort_.load(std::memory_order_acquire)) {
      // Read the flag before popping: every push made before finish() is then visible to the
      // pop, so an empty ring after it really is the end.
      const bool finishing = finishing_.load(std::memory_order_acquire);
      const rt::AudioChunk c = ring_.pop(chunk_);
      if (c.frames == 0) {
        if (finishing) break;
        wakeup_.wait_for(std::chrono::milliseconds(50));
        continue;
      }
      std::span<const float> audio(chunk_.data(), c.frames);
      if (c.first_sample > next_sample_) {
        // Lost audio: silence in its place keeps the recognizer's time = the stream's.
        std::uint64_t gap = c.first_sample - next_sample_;
        gap_samples_.fetch_add(gap, std::memory_order_relaxed);
        while (gap > 0 && !abort_.load(std::memory_order_acquire)) {
          const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(gap, kSilenceFrames));
          decode(std::span<const float>(silence_.data(), n));
          gap -= n;
        }
      } else if (c.first_sample < next_sample_) {
        // Overlap (a producer that went back): the recognizer already heard it; skip it.
        const std::uint64_t skip = std::min<std::uint64_t>(next_sample_ - c.first_sample, c.frames);
        audio = audio.subspan(static_cast<std::size_t>(skip));
      }
      if (!audio.empty()) decode(audio);
    }
    if (!abort_.load(std::memory_order_acquire)) {
      recognizer_.finish();
      emit_pending();
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(lag_mutex_);
    error_ = e.what();
  }
}

RecognizerFeedStats RecognizerFeed::stats() const {
  RecognizerFeedStats s;
  s.events = events_.load(std::memory_order_relaxed);
  s.events_refused = refused_.load(std::memory_order_relaxed);
  s.dropped_samples = ring_.stats().dropped_frames;
  s.gap_samples = gap_samples_.load(std::memory_order_relaxed);
  s.audio_seconds = static_cast<double>(decoded_samples_.load(std::memory_order_relaxed)) / sample_rate_;
  std::vector<double> lags;
  {
    std::lock_guard<std::mutex> lock(lag_mutex_);
    lags = lags_ms_;
    s.error = error_;
  }
  s.lag_p50_ms = quantile(lags, 0.5);
  s.lag_p99_ms = quantile(lags, 0.99);
  return s;
}

}  // namespace jali::speech
