#pragma once
// The streaming engine: many streams (voices), each owned by one of W worker threads, feeding
// any number of frame sinks. docs/engine.md; docs/engine.md has the thread/queue diagram.
//
//   audio thread --SpscAudioRing (ring_seconds, drop+count)--> worker --(per sink) SPSC frame
//   ingest thread --PhonemeQueue (phoneme_capacity, drop+count)-->     queue (drop+count)--> sink thread
//
// Life cycle (control thread): add_stream()/add_sink() ... start() ... producers push through
// input(id) ... wait_finished() ... stop(). stop() (also the destructor) ends every stream with
// what it has, emits the remaining frames, then drains and closes the sinks and joins every
// thread: no thread outlives the engine, none is detached.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/engine/stream_config.h"
#include "runtime/engine/stream_input.h"
#include "runtime/engine/stream_stats.h"
#include "runtime/engine/worker_load.h"
#include "runtime/rt/platform_stall_probe.h"
#include "runtime/sinks/frame_sink.h"

namespace jali::engine {

using StreamId = std::uint32_t;
struct EngineStream;

// What one worker recorded over a run, for a trace (Engine::worker_traces).
struct WorkerTrace {
  std::vector<PassRecord> passes;  // EngineConfig::pass_trace_capacity at most
  std::uint64_t passes_over = 0;   // passes beyond it, counted only
  std::vector<rt::MissWindow> misses;  // Worker::kMissLog at most
  std::uint64_t misses_over = 0;
};

class Engine {
 public:
  // Throws std::invalid_argument for workers < 1.
  explicit Engine(EngineConfig config = {});
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // Control thread, before start(). Builds the stream's pipeline, ring and queue (all of its
  // memory). Its id (Frame::stream) is its index: 0, 1, ... Throws std::invalid_argument for a
  // config the pipeline or ring refuse (no latency, rate outside 1..1e6, worker out of range)
  // and std::logic_error after start().
  StreamId add_stream(const StreamConfig& config);
  // Control thread, before start(). The sink must outlive the engine (or its stop()).
  void add_sink(sinks::FrameSink& sink);

  // Starts the sink threads, then the workers. Throws std::logic_error if called twice.
  void start();

  // The producer face of a stream (valid for the engine's lifetime).
  StreamInput& input(StreamId id);
  std::size_t stream_count() const noexcept { return streams_.size(); }
  // The stream's model horizon (VoicePipeline::horizon(), seconds).
  double horizon(StreamId id) const;

  // Control thread: blocks until every stream has finished (its end_of_input() was consumed and
  // its last frame emitted), or `timeout` passed. True if all finished.
  bool wait_finished(std::chrono::milliseconds timeout);
  // Control thread. Idempotent.
  void stop() noexcept;

  // Any thread, any time.
  EngineStats stats() const;
  // After start(): how the engine's threads are scheduled, e.g. "SCHED_FIFO 70 (workers), 69
  // (sinks)", "normal", or "normal (SCHED_FIFO 70: Operation not permitted)"; with
  // EngineConfig::pin_workers, "; workers pinned to CPUs 0,1" after it.
  const std::string& scheduling() const noexcept;
  // After stop(): the deadline misses the workers kept (Worker::kMissLog each), as windows
  // from audio arrival to emission.
  std::vector<rt::MissWindow> miss_windows() const;
  // After stop(): each worker's recorded passes and misses, in worker order.
  std::vector<WorkerTrace> worker_traces() const;
  // After stop(): each worker's busy time, CPU time and wake count (Worker::load).
  std::vector<WorkerLoad> worker_loads() const;
  // After stop(): one message per sink that failed (e.g. its file could not be written).
  std::vector<std::string> sink_errors() const;
  // Frames dropped by each sink's queues (index = add_sink order).
  std::vector<std::uint64_t> sink_dropped_frames() const;

 private:
  void apply_priority();
  void pin_workers();

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::unique_ptr<EngineStream>> streams_;
};

}  // namespace jali::engine
