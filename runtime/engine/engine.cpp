#include "runtime/engine/engine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "runtime/engine/worker.h"
#include "runtime/rt/cpu_affinity.h"
#include "runtime/rt/thread_priority.h"
#include "runtime/rt/wall_clock.h"
#include "runtime/sinks/sink_runner.h"

namespace jali::engine {

struct Engine::Impl {
  EngineConfig config;
  std::vector<std::unique_ptr<ReadyStreams>> inboxes;  // one per worker
  std::vector<sinks::FrameSink*> sinks;
  std::vector<std::unique_ptr<sinks::SinkRunner>> runners;
  std::vector<std::unique_ptr<Worker>> workers;
  Wakeup finished_signal;
  std::size_t finished_seen = 0;  // control thread: finished_signal rings absorbed so far
  std::string scheduling = "normal";
  bool started = false;
  bool stopped = false;
};

Engine::Engine(EngineConfig config) : impl_(std::make_unique<Impl>()) {
  if (config.workers < 1) throw std::invalid_argument("engine: workers must be >= 1");
  impl_->config = config;
  for (int i = 0; i < config.workers; ++i) impl_->inboxes.push_back(std::make_unique<ReadyStreams>());
}

Engine::~Engine() { stop(); }

StreamId Engine::add_stream(const StreamConfig& config) {
  if (impl_->started) throw std::logic_error("engine: add_stream after start");
  if (!config.pipeline.latency)
    throw std::invalid_argument("engine: a stream needs a latency (look-ahead), not offline mode");
  if (*config.pipeline.latency < 0.0 || !std::isfinite(*config.pipeline.latency))
    throw std::invalid_argument("engine: latency must be >= 0 seconds");
  if (!(config.deadline_seconds > 0.0)) throw std::invalid_argument("engine: deadline must be > 0");
  const auto id = static_cast<StreamId>(streams_.size());
  const int worker = config.worker >= 0 ? config.worker : static_cast<int>(id % impl_->config.workers);
  if (worker >= impl_->config.workers)
    throw std::invalid_argument("engine: stream worker " + std::to_string(worker) + " out of range");
  streams_.push_back(std::make_unique<EngineStream>(id, config, worker, *impl_->inboxes[static_cast<std::size_t>(worker)]));
  return id;
}

void Engine::add_sink(sinks::FrameSink& sink) {
  if (impl_->started) throw std::logic_error("engine: add_sink after start");
  impl_->sinks.push_back(&sink);
}

void Engine::start() {
  if (impl_->started) throw std::logic_error("engine: start called twice");
  const int w = impl_->config.workers;
  // Sink queue capacity from rate × budget: the busiest worker's frame rate × seconds.
  std::vector<double> fps_per_worker(static_cast<std::size_t>(w), 0.0);
  for (const auto& s : streams_) fps_per_worker[static_cast<std::size_t>(s->worker)] += s->config.pipeline.fps;
  const double busiest = *std::max_element(fps_per_worker.begin(), fps_per_worker.end());
  const auto capacity = std::max<std::size_t>(
      1024, static_cast<std::size_t>(std::ceil(busiest * impl_->config.sink_queue_seconds)));
  for (sinks::FrameSink* sink : impl_->sinks)
    impl_->runners.push_back(std::make_unique<sinks::SinkRunner>(*sink, w, capacity));

  std::vector<sinks::SinkRunner*> runners;
  for (auto& r : impl_->runners) runners.push_back(r.get());
  for (int i = 0; i < w; ++i) {
    std::vector<EngineStream*> mine;
    for (auto& s : streams_)
      if (s->worker == i) mine.push_back(s.get());
    impl_->workers.push_back(std::make_unique<Worker>(i, std::move(mine), runners,
                                                      impl_->config.audio_chunk_frames,
                                                      *impl_->inboxes[static_cast<std::size_t>(i)],
                                                      impl_->finished_signal,
                                                      impl_->config.pass_trace_capacity));
  }
  for (auto& worker : impl_->workers) {
    std::vector<Worker*> peers;
    for (auto& other : impl_->workers)
      if (other != worker) peers.push_back(other.get());
    worker->set_peers(std::move(peers), impl_->config.steal_after_seconds);
  }
  impl_->started = true;
  for (auto& r : impl_->runners) r->start();
  for (auto& worker : impl_->workers) worker->start();
  apply_priority();
  if (impl_->config.pin_workers) pin_workers();
}

void Engine::pin_workers() {
  std::string cpus, refused;
  for (std::size_t i = 0; i < impl_->workers.size(); ++i) {
    const int cpu = rt::usable_cpu(static_cast<int>(i));
    if (refused.empty()) refused = impl_->workers[i]->pin_to_cpu(cpu);
    cpus += (i > 0 ? "," : "") + std::to_string(cpu);
  }
  impl_->scheduling += refused.empty() ? "; workers pinned to CPUs " + cpus : "; workers not pinned (" + refused + ")";
}

void Engine::apply_priority() {
  const int p = impl_->config.realtime_priority;
  if (p == 0) return;
  std::string refused;
  for (auto& worker : impl_->workers)
    if (refused.empty()) refused = worker->set_fifo_priority(p);
  const int sink_priority = std::max(1, p - 1);
  for (auto& r : impl_->runners)
    if (refused.empty()) refused = r->set_fifo_priority(sink_priority);
  if (!refused.empty()) {
    // All or nothing: a worker at FIFO next to a sink at normal priority could starve the sink.
    for (auto& worker : impl_->workers) worker->set_fifo_priority(0);
    for (auto& r : impl_->runners) r->set_fifo_priority(0);
    impl_->scheduling = rt::scheduling_text(p, refused);
    return;
  }
  impl_->scheduling = rt::scheduling_text(p, "") + " (workers), " + std::to_string(sink_priority) + " (sinks)";
}

const std::string& Engine::scheduling() const noexcept { return impl_->scheduling; }

StreamInput& Engine::input(StreamId id) {
  if (id >= streams_.size()) throw std::out_of_range("engine: no stream " + std::to_string(id));
  return streams_[id]->input;
}

double Engine::horizon(StreamId id) const {
  if (id >= streams_.size()) throw std::out_of_range("engine: no stream " + std::to_string(id));
  return streams_[id]->horizon;
}

bool Engine::wait_finished(std::chrono::milliseconds timeout) {
  const std::int64_t deadline =
      rt::steady_now_ns() + std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  for (;;) {
    const bool all = std::all_of(streams_.begin(), streams_.end(), [](const auto& s) {
      return s->counters.finished.load(std::memory_order_acquire);
    });
    if (all) return true;
    const std::chrono::microseconds left((deadline - rt::steady_now_ns()) / 1000);
    if (left.count() <= 0) return false;
    impl_->finished_signal.wait_for(left);
  }
}

void Engine::stop() noexcept {
  if (!impl_ || !impl_->started || impl_->stopped) return;
  impl_->stopped = true;
  for (auto& worker : impl_->workers) worker->stop();  // producers of the sink queues end here
  for (auto& r : impl_->runners) r->stop();
}

EngineStats Engine::stats() const {
  EngineStats out;
  out.streams.reserve(streams_.size());
  for (const auto& sp : streams_) {
    const EngineStream& s = *sp;
    const StreamCounters& c = s.counters;
    StreamStats t;
    t.stream = s.input.id();
    t.worker = s.worker;
    t.sample_rate = s.config.pipeline.sample_rate;
    t.fps = s.config.pipeline.fps;
    t.deadline_seconds = s.config.deadline_seconds;
    t.finished = c.finished.load(std::memory_order_acquire);
    t.frames = c.frames.load(std::memory_order_relaxed);
    t.deadline_misses = c.deadline_misses.load(std::memory_order_relaxed);
    t.frames_dropped = c.frames_dropped.load(std::memory_order_relaxed);
    const rt::AudioRingStats ring = s.input.ring().stats();
    t.audio_blocks = ring.pushed_blocks;
    t.audio_frames = ring.pushed_frames;
    t.audio_blocks_dropped = ring.dropped_blocks;
    t.audio_frames_dropped = ring.dropped_frames;
    t.gaps = c.gaps.load(std::memory_order_relaxed);
    t.gap_frames = c.gap_frames.load(std::memory_order_relaxed);
    t.overlap_frames = c.overlap_frames.load(std::memory_order_relaxed);
    t.phonemes_queued = s.input.phonemes().pushed();
    t.phonemes_dropped = s.input.phonemes().dropped();
    t.phonemes_accepted = c.phonemes_accepted.load(std::memory_order_relaxed);
    t.phonemes_rejected = c.phonemes_rejected.load(std::memory_order_relaxed);
    t.phonemes_late = c.phonemes_late.load(std::memory_order_relaxed);
    t.nonfinite_samples = c.nonfinite_samples.load(std::memory_order_relaxed);
    t.pulses_dropped = c.pulses_dropped.load(std::memory_order_relaxed);
    t.controls_queued = s.input.controls().pushed();
    t.controls_dropped = s.input.controls().dropped();
    // Acquire, and before the state they set: a count includes only controls whose state is seen.
    t.controls_applied = c.controls_applied.load(std::memory_order_acquire);
    t.controls_rejected = c.controls_rejected.load(std::memory_order_acquire);
    t.muted = c.muted.load(std::memory_order_relaxed);
    t.latency_seconds = static_cast<double>(c.latency_us.load(std::memory_order_relaxed)) / 1e6;
    t.latency_max_ns = c.latency.max();
    t.latency_mean_ns = c.latency.mean();
    t.latency_p50_ns = c.latency.quantile(0.5);
    t.latency_p99_ns = c.latency.quantile(0.99);
    out.streams.push_back(t);
  }
  return out;
}

std::vector<rt::MissWindow> Engine::miss_windows() const {
  std::vector<rt::MissWindow> out;
  for (const auto& w : impl_->workers) out.insert(out.end(), w->misses().events().begin(), w->misses().events().end());
  return out;
}

std::vector<WorkerTrace> Engine::worker_traces() const {
  std::vector<WorkerTrace> out;
  for (const auto& w : impl_->workers) {
    WorkerTrace t;
    t.passes.assign(w->passes().events().begin(), w->passes().events().end());
    t.passes_over = w->passes().over();
    t.misses.assign(w->misses().events().begin(), w->misses().events().end());
    t.misses_over = w->misses().over();
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<WorkerLoad> Engine::worker_loads() const {
  std::vector<WorkerLoad> out;
  for (const auto& w : impl_->workers) out.push_back(w->load());
  return out;
}

std::vector<std::string> Engine::sink_errors() const {
  std::vector<std::string> errors;
  for (const auto& r : impl_->runners)
    if (auto e = r->error()) errors.push_back(*e);
  return errors;
}

std::vector<std::uint64_t> Engine::sink_dropped_frames() const {
  std::vector<std::uint64_t> out;
  for (const auto& r : impl_->runners) out.push_back(r->dropped_frames());
  return out;
}

}  // namespace jali::engine
