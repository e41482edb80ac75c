#pragma once
// Configuration of one stream (a voice / character) and of the engine as a whole.
#include <cstddef>

#include "runtime/pipeline/voice_pipeline.h"

namespace jali::engine {

struct StreamConfig {
  // The voice's pipeline: sample_rate (16..48 kHz for devices; files as they are), fps,
  // latency L in seconds (std::nullopt is not allowed for a stream: it must release frames as
  // audio arrives), stats mode. pipeline.stream_id is set by the engine to the stream's index.
  PipelineConfig pipeline;
  double deadline_seconds = 0.002;   // D: a frame later than arrival + D is a deadline miss
  double ring_seconds = 1.0;         // audio buffered between the audio thread and the worker
  std::size_t min_block_frames = 32; // smallest audio block expected (sizes the ring's headers)
  std::size_t phoneme_capacity = 1024;  // ingest queue bound (events)
  std::size_t control_capacity = 64;    // live-control queue bound (controls between two wakes)
  int worker = -1;                   // owning worker; -1: round robin by stream index
};

struct EngineConfig {
  int workers = 1;                   // engine worker threads (>= 1)
  // SCHED_FIFO priority of the worker threads (1..99), sink threads one below; 0 = normal
  // scheduling. Refused (no permission): the threads run at normal priority and
  // Engine::scheduling() says why.
  int realtime_priority = 0;
  // Per worker and sink: frames queued at most = sink_queue_seconds × the fps of the streams on
  // that worker (at least 1024). A sink that stalls longer loses frames (counted), nothing else.
  double sink_queue_seconds = 2.0;
  std::size_t audio_chunk_frames = 1024;  // worker scratch: samples popped per pipeline push at most
  // Work stealing: a worker whose streams have waited this long without it taking them (its CPU
  // held by the host or another thread, or a long pass) is helped by the others; <= 0: never.
  // A quarter of the default 2 ms deadline: early enough to save the frame, late enough that a
  // worker in an ordinary pass keeps its streams (and their state in its core's caches).
  double steal_after_seconds = 0.0005;
  // Worker i runs only on the i-th usable CPU (wrapping). Off by default: the scheduler balances
  // better. For measuring a held CPU (`jali bench --hold-cpu`), where a worker must not simply
  // move away from it.
  bool pin_workers = false;
  // Per worker: service passes recorded for a trace (Worker::passes), the first this many; 0 = none
  // (and no CPU-time reads per pass).
  std::size_t pass_trace_capacity = 0;
};

}  // namespace jali::engine
