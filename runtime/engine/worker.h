#pragma once
// An engine worker: one thread that owns a set of streams and runs their pipelines.
//
// Per wake (its inbox, ReadyStreams, is marked when audio, a phoneme, a control or end-of-input
// arrives for one of its streams, or rung on stop) it services each stream marked since the last
// pass, and only those, inside a rt::RealtimeScope: live controls are applied
// to the pipeline first and again before every audio chunk (so between two frames); phonemes from the ingest queue go to
// a held list; audio chunks from the ring go through the stream's clock (gaps become push_gap,
// repeated samples are skipped) into the pipeline, split exactly at the release sample of each
// held phoneme and at the sample that releases the next frame (t_k + L), so every frame is
// computed from exactly the same input whatever the block sizes; released frames are stamped (audio arrival, emit), checked against the deadline
// and offered to every sink's queue. Nothing in that path allocates, locks or blocks; the thread
// sleeps only on its doorbell.
//
// Work stealing: after its own pass, a worker looks at its peers' inboxes; one whose marks have
// waited longer than EngineConfig::steal_after_seconds (its CPU held by the host, or a long pass)
// gets help: the helper takes the marked slots and services those streams itself (a helper asleep
// for want of its own input is rung by those marks: ReadyStreams::set_helpers). A stream is
// serviced by one worker at a time (EngineStream::busy, a try-lock: whoever cannot take it marks
// it again instead of waiting), and a worker services a stream only once every frame the previous
// one queued for it has been taken by the sinks (SinkRunner::taken), so frames leave in order.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "runtime/engine/phoneme_queue.h"
#include "runtime/engine/ready_streams.h"
#include "runtime/engine/stream_config.h"
#include "runtime/engine/stream_input.h"
#include "runtime/engine/stream_stats.h"
#include "runtime/engine/worker_load.h"
#include "runtime/rt/wakeup.h"
#include "runtime/rt/bounded_log.h"
#include "runtime/rt/latency_histogram.h"
#include "runtime/rt/platform_stall_probe.h"
#include "runtime/rt/stream_clock.h"
#include "runtime/sinks/sink_runner.h"
#include "runtime/pipeline/voice_pipeline.h"

namespace jali::engine {

// Counters of one stream: written by its worker only, read from any thread (relaxed).
struct StreamCounters {
  std::atomic<std::uint64_t> frames{0};
  std::atomic<std::uint64_t> deadline_misses{0};
  std::atomic<std::uint64_t> frames_dropped{0};
  std::atomic<std::uint64_t> gaps{0};
  std::atomic<std::uint64_t> gap_frames{0};
  std::atomic<std::uint64_t> overlap_frames{0};
  std::atomic<std::uint64_t> phonemes_accepted{0};
  std::atomic<std::uint64_t> phonemes_rejected{0};
  std::atomic<std::uint64_t> phonemes_late{0};
  std::atomic<std::uint64_t> nonfinite_samples{0};
  std::atomic<std::uint64_t> pulses_dropped{0};
  std::atomic<std::uint64_t> controls_applied{0};
  std::atomic<std::uint64_t> controls_rejected{0};
  std::atomic<std::int64_t> latency_us{0};  // the look-ahead in force (live controls change it)
  std::atomic<bool> muted{false};
  std::atomic<bool> finished{false};
  rt::CoarseHistogram latency;  // emit - audio arrival, ns, per frame
};

// Everything of one stream. Built on the control thread; after start() only the worker holding
// `busy` touches the pipeline, clock, held list and counters (its owner, or a peer helping it).
struct EngineStream {
  EngineStream(std::uint32_t id, const StreamConfig& config, int worker, ReadyStreams& worker_inbox);

  StreamConfig config;
  int worker;
  StreamInput input;
  VoicePipeline pipeline;
  rt::StreamClock clock;
  double horizon = 0.0;
  std::int64_t deadline_ns = 0;
  StreamCounters counters;

  // Worker-private.
  std::vector<TimedPhoneme> held;  // FIFO ring, capacity = phoneme_capacity (allocated here)
  std::size_t held_head = 0;
  std::size_t held_count = 0;
  std::uint64_t fed_samples = 0;   // audio + gap samples pushed into the pipeline
  std::uint64_t frames_out = 0;    // frames pulled from the pipeline so far (= next frame index)
  std::int64_t arrival_ns = 0;     // arrival of the audio being pushed
  std::uint64_t last_block_frames = 0;  // the producer's latest block size (the wake point's margin)
  bool finished = false;

  // Who may service it: acquire to take the stream over, release when done, so the next worker
  // to take it sees everything the last one wrote.
  std::atomic<bool> busy{false};
  int last_producer = 0;                 // the worker that queued its latest frames
  std::vector<std::uint64_t> sink_marks;  // per sink: that worker's SinkRunner::queued() after them
};

class Worker {
 public:
  // `streams`: the ones this worker owns, each holding a slot of `inbox`. `sinks`: every sink
  // runner (this worker is producer `index` of each). Scratch allocated here.
  Worker(int index, std::vector<EngineStream*> streams, std::vector<sinks::SinkRunner*> sinks,
         std::size_t audio_chunk_frames, ReadyStreams& inbox, Wakeup& finished_signal,
         std::size_t pass_trace_capacity = 0);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Control thread, before start(): the workers this one may help (work stealing), and after
  // how long a peer's waiting marks count as stuck (<= 0: never help).
  void set_peers(std::vector<Worker*> peers, double steal_after_seconds);

  void start();
  // Control thread, after start(): SCHED_FIFO at `priority`; "" or why not (rt::set_fifo_priority).
  std::string set_fifo_priority(int priority);
  // Control thread, after start(): runs only on `cpu`; "" or why not (rt::pin_thread).
  std::string pin_to_cpu(int cpu);
  // After stop(): the first kMissLog deadline misses (arrival, emit), to be read against the
  // platform's stalls (rt::PlatformStallProbe). Later misses are counted, not kept.
  static constexpr std::size_t kMissLog = 4096;
  const rt::BoundedLog<rt::MissWindow>& misses() const noexcept { return misses_; }
  // After stop(): the first passes (EngineConfig::pass_trace_capacity), empty if not asked for.
  const rt::BoundedLog<PassRecord>& passes() const noexcept { return passes_; }
  // Control thread: services what is queued, finishes every stream still open, joins.
  void stop() noexcept;
  // After stop(): where the thread's time went. busy = wall time inside service passes; cpu =
  // the thread's CPU time (busy + waking, spinning and sleeping in the kernel); passes = wakes.
  WorkerLoad load() const noexcept { return load_; }

 private:
  void run() noexcept;
  void set_wake_point(EngineStream& s) noexcept;
  // Services `s` if this worker may now (not busy elsewhere, its earlier frames taken by the
  // sinks); false if not (the caller marks it again).
  bool try_service(EngineStream& s) noexcept;
  bool frames_in_order_from_here(const EngineStream& s) const noexcept;
  // Services the marked streams of every peer whose marks have waited steal_after_ns_; true if
  // some peer has marks that are not stuck yet (look again soon).
  bool help_peers(std::int64_t now) noexcept;
  void finish_at_stop(EngineStream& s) noexcept;
  void service(EngineStream& s) noexcept;
  void take_phonemes(EngineStream& s) noexcept;
  void take_controls(EngineStream& s) noexcept;
  bool apply(EngineStream& s, const StreamControl& c) noexcept;
  void release_due(EngineStream& s, bool all) noexcept;
  void feed_audio(EngineStream& s, std::span<const float> samples) noexcept;
  void feed_gap(EngineStream& s, std::uint64_t samples) noexcept;
  std::uint64_t next_cut(const EngineStream& s, std::uint64_t want) const noexcept;
  void emit(EngineStream& s) noexcept;
  void announce_frames() noexcept;  // rings the sinks if emit() queued frames since the last time
  void ring_sinks() noexcept;
  void finish(EngineStream& s, std::int64_t arrival_ns) noexcept;
  void publish_counters(EngineStream& s) noexcept;

  int index_;
  std::vector<EngineStream*> streams_;  // indexed by inbox slot
  std::vector<sinks::SinkRunner*> sinks_;
  std::vector<float> audio_scratch_;
  std::vector<Frame> frame_scratch_;
  rt::BoundedLog<rt::MissWindow> misses_{kMissLog};
  rt::BoundedLog<PassRecord> passes_;
  ReadyStreams& inbox_;
  Wakeup& finished_signal_;
  WorkerLoad load_;  // worker-written; read after join
  std::size_t unannounced_count_ = 0;  // frames emit() queued that no sink has been rung for
  std::vector<Worker*> peers_;
  std::int64_t steal_after_ns_ = 0;  // 0: no helping
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace jali::engine
