#pragma once
// File replay through the live path: one thread plays any number of (audio, phonemes) pairs into
// engine streams, block by block, as an audio device and an aligner would.
//
//   realtime = true: block j of a stream is pushed when its last sample would have been
//     recorded (wall start + offset + (j+1)·block/rate, offsets staggering the streams evenly
//     over stagger_seconds: one block period by default, as independent devices would be; 0
//     for one shared device). A full ring drops (counted).
//   realtime = false (as fast as possible): the same blocks and the same release points, but the
//     feeder waits (for the workers to mark the streams they drained) while more than
//     max_ahead_seconds of a stream's audio is unconsumed: backpressure instead of drops, and
//     latency that measures the engine, not a queue the feeder filled.
//
// Phonemes: the simulated aligner has phoneme p at media time end(p) + aligner_lag. Each event
// goes to the ingest queue before the audio block that reaches that time, stamped with its
// release sample; the worker hands it to the pipeline exactly there. So output depends only on
// the inputs, never on thread timing, and is the same in both modes. A source with its own
// availability times (the recognizer run over the file: each event's `available` media time)
// gives them as `release_samples` instead, one per phoneme.
//
// Threads: construct/start/join/stop on a control thread. The feeder thread's audio pushes run
// inside a rt::RealtimeScope (it plays the audio thread's part).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "coarticulation/vocabulary/phoneme.h"
#include "runtime/engine/stream_input.h"
#include "runtime/engine/ready_streams.h"
#include "runtime/rt/bounded_log.h"

namespace jali::engine {

struct ReplayStream {
  StreamInput* input = nullptr;
  std::span<const float> samples;         // mono at input->sample_rate(); must outlive the feeder
  std::span<const PhonemeEvent> phonemes; // media-time order; must outlive the feeder
  double aligner_lag_seconds = 0.0;       // >= 0
  // Optional: the sample before which each phoneme is released (one per phoneme, non-decreasing;
  // must outlive the feeder). Empty: end time + aligner_lag_seconds.
  std::span<const std::uint64_t> release_samples;
  // Optional: each phoneme's kind (one per phoneme): tentative sets (a recognizer's unstable
  // tail) go to StreamInput::push_tentative. Empty: all final.
  std::span<const PhonemeKind> kinds;
};

// One wake of the real-time feeder, for a trace (ReplayConfig::tick_trace_capacity): when it
// woke, when it had pushed every block then due, and how many.
struct FeederTick {
  std::int64_t begin_ns = 0;  // steady clock
  std::int64_t end_ns = 0;
  std::uint32_t blocks = 0;
};

struct ReplayConfig {
  bool realtime = false;
  std::size_t block_frames = 256;    // samples per pushed block (a typical device period)
  double max_ahead_seconds = 0.02;   // as fast as possible: unconsumed audio per stream at most
  // realtime: the streams' start instants are spread evenly over this span; < 0 = one block
  // period (independent devices: their block instants differ, their frame instants fall within
  // two block periods); 1/fps spreads the frame instants too (voices started at unrelated
  // times); 0 = none (every stream on one device: blocks and frames at the same instants).
  double stagger_seconds = -1.0;
  // realtime: the feeder wakes at most once per tick and pushes every block due by then (each
  // stamped with its push time, so lateness shows as latency, never hides). 0: one wake per
  // block instant, as independent devices would; hundreds of simulated devices then cost the
  // feeder a system call per block, which a tick of a fraction of a period avoids.
  double tick_seconds = 0.0;
  // SCHED_FIFO priority of the feeder thread (0: normal). It plays the devices' audio threads,
  // which run above the engine's workers (a device callback is never held up by processing):
  // give it a priority above EngineConfig::realtime_priority. Refused: see scheduling().
  int realtime_priority = 0;
  // realtime: the first this many ticks are recorded (ticks()); 0 = none.
  std::size_t tick_trace_capacity = 0;
};

class ReplayFeeder {
 public:
  // Throws std::invalid_argument for a null input, a negative lag, block_frames == 0, or
  // release_samples that are neither empty nor one per phoneme.
  ReplayFeeder(std::vector<ReplayStream> streams, ReplayConfig config);
  ~ReplayFeeder();  // stop()
  ReplayFeeder(const ReplayFeeder&) = delete;
  ReplayFeeder& operator=(const ReplayFeeder&) = delete;

  void start();
  // Blocks until every stream was played entirely and ended. Joins the thread.
  void join() noexcept;
  // Abandons the replay: stops feeding, ends every input, joins. Idempotent.
  void stop() noexcept;
  bool done() const noexcept { return done_.load(std::memory_order_acquire); }
  // After start(): "normal", "SCHED_FIFO N" or "normal (why the priority was refused)".
  const std::string& scheduling() const noexcept { return scheduling_; }
  // After join() or stop(): the recorded ticks (ReplayConfig::tick_trace_capacity).
  const rt::BoundedLog<FeederTick>& ticks() const noexcept { return ticks_; }

 private:
  struct Cursor {
    ReplayStream stream;
    std::vector<std::uint64_t> release;  // release sample of each phoneme
    std::size_t next_phoneme = 0;
    std::size_t next_sample = 0;
    std::int64_t offset_ns = 0;  // realtime stagger
    std::int64_t due_ns = 0;     // realtime: when the next block's last sample is recorded
    bool ended = false;
  };
  void run() noexcept;
  bool push_block(Cursor& c, std::int64_t now_ns) noexcept;  // false: stream ended
  void refill(Cursor& c, std::size_t& open) noexcept;        // as fast as possible
  std::int64_t next_due(const Cursor& c, std::int64_t start_ns) const noexcept;
  std::uint64_t ahead_limit(const Cursor& c) const noexcept;
  void run_realtime() noexcept;
  void run_as_fast_as_possible() noexcept;

  std::vector<Cursor> cursors_;
  ReplayConfig config_;
  // As fast as possible: the streams the workers have drained (one slot per cursor, marked by
  // the workers; its doorbell wakes the feeder).
  ReadyStreams drained_;
  rt::BoundedLog<FeederTick> ticks_;
  std::atomic<bool> abort_{false};
  std::atomic<bool> done_{false};
  std::string scheduling_ = "normal";
  std::thread thread_;
};

}  // namespace jali::engine
