#pragma once
// The live recognizer as a phoneme source: a PhoneRecognizer on its own (non-real-time) thread,
// fed from an SPSC audio ring that the device callback fills, pushing every event into an engine
// stream (StreamInput::push_phoneme) as soon as the recognizer made it final.
//
//   device callback --push_audio()--> [SpscAudioRing, ring_seconds] --> feed thread
//     --PhoneRecognizer::process()--> events --push_phoneme(e, available sample)--> engine
//
// Real-time edge: push_audio is one ring push and one doorbell ring; it never allocates, locks
// or blocks. A block that does not fit (the recognizer fell behind by more than ring_seconds) is
// dropped and counted.
//
// Gaps: the stream's sample indices are the recognizer's media time. A jump in first_sample
// (audio the device lost, or a block this ring dropped) is fed to the recognizer as that many
// samples of digital silence, so every later event keeps its place on the stream's time line
// (counted as gap_samples). Audio before index 0 of the first block is treated the same way.
//
// Release: each event goes to the stream with release_sample = the sample at which it became
// available, so a worker that runs behind the recognizer still cannot use an event earlier than
// a live recognizer could have known it (the same rule as `jali stream` without --phonemes);
// a worker that is ahead takes it on arrival.
//
// Threads: construct (loads the model, about 0.2 s; throws RecognizerError if it is missing),
// start(), finish(), stop() and stats() on a control thread; push_audio on the single audio
// producer; the feed thread is internal.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "coarticulation/vocabulary/phoneme.h"
#include "runtime/engine/stream_input.h"
#include "runtime/rt/wakeup.h"
#include "runtime/rt/spsc_audio_ring.h"
#include "runtime/speech/pocketsphinx_recognizer.h"

namespace jali::speech {

struct RecognizerFeedConfig {
  RecognizerConfig recognizer;     // .sample_rate = the stream's (device's) rate
  double ring_seconds = 2.0;       // audio the feed thread may fall behind by before drops
  std::size_t min_block_frames = 16;  // smallest device block expected (sizes the ring headers)
};

struct RecognizerFeedStats {
  std::uint64_t events = 0;          // events the recognizer emitted
  std::uint64_t events_refused = 0;  // of those, refused by the stream (its phoneme queue full)
  std::uint64_t dropped_samples = 0; // audio that did not fit the ring (then fed as a gap)
  std::uint64_t gap_samples = 0;     // silence fed for jumps in first_sample
  double audio_seconds = 0.0;        // media time decoded so far
  double lag_p50_ms = 0.0;           // event available - event end (media time); NaN: no event
  double lag_p99_ms = 0.0;
  std::string error;                 // the recognizer failed on its thread ("" = fine)
};

// Where the events go: returns false if the event was refused (counted).
using RecognizedEventSink = std::function<bool(const PhonemeEvent& event, std::uint64_t release_sample)>;
// Tentative events (RecognizerConfig::tentative): `first` starts a new set.
using TentativeEventSink =
    std::function<bool(const PhonemeEvent& event, bool first, std::uint64_t release_sample)>;

class RecognizerFeed {
 public:
  // Events into `stream` (push_phoneme). The stream must outlive the feed.
  RecognizerFeed(const RecognizerFeedConfig& config, engine::StreamInput& stream);
  // Events to any sink (called on the feed thread).
  RecognizerFeed(const RecognizerFeedConfig& config, RecognizedEventSink sink);
  ~RecognizerFeed();  // stop()
  RecognizerFeed(const RecognizerFeed&) = delete;
  RecognizerFeed& operator=(const RecognizerFeed&) = delete;

  // Audio producer only (real-time safe). `first_sample`: stream index of mono[0].
  void push_audio(std::span<const float> mono, std::uint64_t first_sample) noexcept;

  void start();
  // After the audio producer has stopped: decodes what is buffered, emits the final events
  // (PhoneRecognizer::finish), joins the thread. Blocks for the decoding left (a few ms per
  // 100 ms of buffered audio). Idempotent.
  void finish() noexcept;
  // Abandons: the thread ends after its current block, buffered audio is not decoded. Joins.
  void stop() noexcept;

  RecognizerFeedStats stats() const;

 private:
  void run() noexcept;
  void decode(std::span<const float> samples);
  void emit_pending();

  PhoneRecognizer recognizer_;
  RecognizedEventSink sink_;
  TentativeEventSink tentative_sink_;  // none: tentative sets are not passed on
  rt::SpscAudioRing ring_;
  engine::Wakeup wakeup_;
  std::thread thread_;
  std::atomic<bool> finishing_{false};
  std::atomic<bool> abort_{false};
  std::atomic<std::uint64_t> events_{0};
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::uint64_t> gap_samples_{0};
  std::atomic<std::uint64_t> decoded_samples_{0};
  int sample_rate_;
  // Feed thread only.
  std::uint64_t next_sample_ = 0;  // stream index the recognizer expects next
  std::vector<float> chunk_;
  std::vector<float> silence_;
  std::vector<TimedPhonemeEvent> pending_;
  // Shared with stats() (both non-real-time threads).
  mutable std::mutex lag_mutex_;
  std::vector<double> lags_ms_;
  std::string error_;
};

}  // namespace jali::speech
