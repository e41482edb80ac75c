#include "runtime/engine/worker.h"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include "runtime/pipeline/phonemes_ahead.h"
#include "runtime/rt/cpu_affinity.h"
#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/thread_cpu_clock.h"
#include "runtime/rt/thread_name.h"
#include "runtime/rt/thread_priority.h"
#include "runtime/rt/wall_clock.h"

namespace jali::engine {

namespace {
constexpr std::size_t kFrameScratch = 64;

// A quarter of the smallest sink queue (1024 frames, Engine::start).
constexpr std::size_t kAnnounceEvery = 256;
// How soon a worker retries a stream it had to put off (busy on a helper, or its frames from the
// helper not yet taken by the sinks): the helper's service is microseconds.
constexpr std::chrono::microseconds kRetry{100};

PipelineConfig with_id(PipelineConfig c, std::uint32_t id) {
  c.stream_id = id;
  return c;
}
}  // namespace

EngineStream::EngineStream(std::uint32_t id, const StreamConfig& cfg, int worker_index,
                           ReadyStreams& worker_inbox)
    : config(cfg),
      worker(worker_index),
      input(id, cfg.pipeline.sample_rate,
            rt::ring_config_for(cfg.pipeline.sample_rate, cfg.ring_seconds, cfg.min_block_frames),
            cfg.phoneme_capacity, cfg.control_capacity, worker_inbox),
      pipeline(with_id(cfg.pipeline, id)),
      clock(cfg.pipeline.sample_rate),
      horizon(pipeline.horizon()),
      deadline_ns(static_cast<std::int64_t>(std::llround(cfg.deadline_seconds * 1e9))),
      held(cfg.phoneme_capacity) {
  config.pipeline.stream_id = id;
  counters.latency_us.store(std::llround(cfg.pipeline.latency.value_or(0.0) * 1e6), std::memory_order_relaxed);
}

Worker::Worker(int index, std::vector<EngineStream*> streams, std::vector<sinks::SinkRunner*> sinks,
               std::size_t audio_chunk_frames, ReadyStreams& inbox, Wakeup& finished_signal,
               std::size_t pass_trace_capacity)
    : index_(index),
      streams_(inbox.slots(), nullptr),
      sinks_(std::move(sinks)),
      audio_scratch_(std::max<std::size_t>(audio_chunk_frames, 1)),
      frame_scratch_(kFrameScratch),
      passes_(pass_trace_capacity),
      inbox_(inbox),
      finished_signal_(finished_signal) {
  for (EngineStream* s : streams) {
    const std::uint32_t slot = s->input.inbox_slot();
    if (slot >= streams_.size() || streams_[slot] != nullptr)
      throw std::logic_error("Worker: stream slots do not match the inbox");
    streams_[slot] = s;
  }
  for (EngineStream* s : streams_) {
    if (s == nullptr) throw std::logic_error("Worker: an inbox slot has no stream");
    s->last_producer = index_;
    s->sink_marks.assign(sinks_.size(), 0);
  }
}

void Worker::set_peers(std::vector<Worker*> peers, double steal_after_seconds) {
  if (thread_.joinable()) throw std::logic_error("Worker::set_peers: already running");
  peers_ = std::move(peers);
  steal_after_ns_ = steal_after_seconds > 0.0 ? std::llround(steal_after_seconds * 1e9) : 0;
  // Marks of ours that wait too long wake the peers, so one asleep with nothing of its own helps.
  std::vector<ReadyStreams*> helpers;
  if (steal_after_ns_ > 0)
    for (Worker* peer : peers_) helpers.push_back(&peer->inbox_);
  inbox_.set_helpers(std::move(helpers), steal_after_ns_);
}

Worker::~Worker() { stop(); }

void Worker::start() {
  if (thread_.joinable()) throw std::logic_error("Worker::start: already running");
  thread_ = std::thread([this] {
    rt::name_this_thread("jali-work", index_);
    run();
  });
}

std::string Worker::set_fifo_priority(int priority) { return rt::set_fifo_priority(thread_, priority); }

std::string Worker::pin_to_cpu(int cpu) { return rt::pin_thread(thread_, cpu); }

void Worker::stop() noexcept {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  inbox_.ring();
  thread_.join();
}

void Worker::run() noexcept {
  bool retry = false;  // a stream was put off: look again soon even if nothing rings
  bool watch = false;  // a peer has marks waiting: look again before they count as stuck
  for (;;) {
    if (retry || watch) {
      inbox_.wait_for(retry ? kRetry : std::max(kRetry, std::chrono::microseconds(steal_after_ns_ / 1000)));
    } else {
      inbox_.wait();
    }
    const bool stopping = stopping_.load(std::memory_order_acquire);
    {
      rt::RealtimeScope scope;
      const std::int64_t begin = rt::steady_now_ns();
      const std::int64_t cpu_begin = passes_.enabled() ? rt::thread_cpu_ns() : 0;
      const std::uint64_t services_before = load_.services, helped_before = load_.helped_services;
      retry = false;
      inbox_.take([this, &retry](std::uint32_t slot) {
        if (try_service(*streams_[slot])) return;
        inbox_.remark(slot);
        ++load_.deferred_services;
        retry = true;
      });
      watch = false;
      if (steal_after_ns_ > 0 && !stopping) {
        watch = help_peers(rt::steady_now_ns());
      }
      announce_frames();
      const std::int64_t end = rt::steady_now_ns();
      load_.busy_ns += end - begin;
      ++load_.passes;
      if (passes_.enabled())
        passes_.push({begin, end, rt::thread_cpu_ns() - cpu_begin, static_cast<std::uint32_t>(load_.services - services_before),
                      static_cast<std::uint32_t>(load_.helped_services - helped_before)});
    }
    if (stopping) {
      // Whatever input is still open ends now, with what it has.
      for (EngineStream* s : streams_) finish_at_stop(*s);
      announce_frames();
      load_.cpu_ns = rt::thread_cpu_ns();
      return;
    }
  }
}

bool Worker::frames_in_order_from_here(const EngineStream& s) const noexcept {
  if (s.last_producer == index_) return true;
  for (std::size_t k = 0; k < sinks_.size(); ++k)
    if (!sinks_[k]->taken(s.last_producer, s.sink_marks[k])) return false;
  return true;
}

bool Worker::try_service(EngineStream& s) noexcept {
  if (s.busy.exchange(true, std::memory_order_acquire)) return false;
  const bool ok = frames_in_order_from_here(s);
  if (ok) service(s);
  s.busy.store(false, std::memory_order_release);
  return ok;
}

bool Worker::help_peers(std::int64_t now) noexcept {
  bool waiting = false;
  for (Worker* peer : peers_) {
    const std::int64_t since = peer->inbox_.pending_since_ns();
    if (since == 0 || peer->stopping_.load(std::memory_order_acquire)) continue;
    if (now - since < steal_after_ns_) {
      waiting = true;  // not stuck yet
      continue;
    }
    bool put_back = false;
    peer->inbox_.take([this, peer, &put_back](std::uint32_t slot) {
      if (try_service(*peer->streams_[slot])) {
        ++load_.helped_services;
      } else {
        peer->inbox_.mark(slot);  // the owner is on it, or the frames are not taken yet: its turn
        put_back = true;
      }
    });
    // A stuck owner has not rung the sinks for the frames of its pass so far; until they take
    // those, its streams cannot be helped without overtaking them. Ring the sinks for it.
    if (put_back) ring_sinks();
  }
  return waiting;
}

// Not real time (the engine is stopping): waits for a helper still on the stream, and for the
// sinks to take the frames it queued, then services what is in flight and ends the stream.
void Worker::finish_at_stop(EngineStream& s) noexcept {
  for (;;) {
    if (!s.busy.exchange(true, std::memory_order_acquire)) {
      if (frames_in_order_from_here(s)) break;
      s.busy.store(false, std::memory_order_release);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  // What is still in flight first (the stopping pass may have had to put this stream off).
  service(s);
  if (!s.finished) finish(s, rt::steady_now_ns());
  s.busy.store(false, std::memory_order_release);
}

void Worker::take_phonemes(EngineStream& s) noexcept {
  const std::size_t cap = s.held.size();
  while (s.held_count < cap) {
    TimedPhoneme& slot = s.held[(s.held_head + s.held_count) % cap];
    if (!s.input.phonemes_.try_pop(slot)) break;
    // A phoneme far ahead of the audio (a whole line sent at once) waits until its audio is
    // near: no frame before then depends on it (the lead is beyond the model's horizon), and the
    // frame sampler, which holds every pulse from its phoneme's push until sampling passes it,
    // has room for seconds of pulses, not a whole line's. Starts are in order, so holds are too.
    const double hold = slot.event.start.seconds - PhonemesAhead::kLeadSeconds;
    if (hold > 0.0 && std::isfinite(hold))
      slot.release_sample = std::max(slot.release_sample,
                                     static_cast<std::uint64_t>(hold * s.config.pipeline.sample_rate));
    ++s.held_count;
  }
}

void Worker::take_controls(EngineStream& s) noexcept {
  StreamControl c;
  bool any = false;
  while (s.input.controls_.try_pop(c)) {
    auto& n = apply(s, c) ? s.counters.controls_applied : s.counters.controls_rejected;
    // Release: whoever reads the count (acquire) also sees the state the control set (muted,
    // latency_us), stored just before.
    n.store(n.load(std::memory_order_relaxed) + 1, std::memory_order_release);
    any = true;
  }
  // A shorter look-ahead may have made frames due right now.
  if (any) emit(s);
}

bool Worker::apply(EngineStream& s, const StreamControl& c) noexcept {
  VoicePipeline& p = s.pipeline;
  switch (c.kind) {
    case StreamControlKind::JawOverride:
      return p.set_ja_override(c.release ? std::nullopt : std::optional<float>(c.value));
    case StreamControlKind::LipOverride:
      return p.set_li_override(c.release ? std::nullopt : std::optional<float>(c.value));
    case StreamControlKind::Latency:
      if (!p.set_latency(c.value)) return false;
      s.counters.latency_us.store(std::llround(static_cast<double>(c.value) * 1e6), std::memory_order_relaxed);
      return true;
    case StreamControlKind::Mute:
      p.set_muted(c.value != 0.0f);
      s.counters.muted.store(p.muted(), std::memory_order_relaxed);
      return true;
  }
  return false;
}

void Worker::release_due(EngineStream& s, bool all) noexcept {
  const std::size_t cap = s.held.size();
  bool pushed = false;
  while (s.held_count > 0) {
    const TimedPhoneme& p = s.held[s.held_head];
    if (!all && p.release_sample > s.fed_samples) break;
    if (p.kind == PhonemeKind::Final)
      s.pipeline.push_phoneme(p.event);  // rejections are counted by the pipeline
    else
      s.pipeline.push_tentative(p.event, p.kind == PhonemeKind::TentativeFirst);
    s.held_head = (s.held_head + 1) % cap;
    --s.held_count;
    pushed = true;
  }
  if (pushed) emit(s);
}

namespace {
// The first sample count at which the pipeline releases frame k: the audio must reach
// t_k + L and go beyond t_k (VoicePipeline::pull_frames), evaluated in the pipeline's own
// arithmetic (samples / rate against k / fps) so the cut lands on the very sample.
std::uint64_t frame_release_sample(const EngineStream& s, std::uint64_t k) noexcept {
  const double rate = s.config.pipeline.sample_rate;
  const double t = static_cast<double>(k) / s.config.pipeline.fps;
  const double latency = s.pipeline.latency().value_or(0.0);  // live controls may change it
  auto released = [&](std::uint64_t n) {
    const double end = static_cast<double>(n) / rate;
    return !(t >= end) && !(t + latency > end);
  };
  auto n = static_cast<std::uint64_t>(std::max(0.0, std::ceil((t + latency) * rate)));
  while (!released(n)) ++n;
  while (n > 0 && released(n - 1)) --n;
  return n;
}
}  // namespace

// How many of `want` samples to push next: up to the next held phoneme's release point or the
// next frame's release point, whichever comes first (always >= 1).
std::uint64_t Worker::next_cut(const EngineStream& s, std::uint64_t want) const noexcept {
  std::uint64_t n = want;
  if (s.held_count > 0) {
    const std::uint64_t r = s.held[s.held_head].release_sample;
    if (r > s.fed_samples) n = std::min(n, r - s.fed_samples);
  }
  const std::uint64_t f = frame_release_sample(s, s.frames_out);
  if (f > s.fed_samples) n = std::min(n, f - s.fed_samples);
  return std::max<std::uint64_t>(n, 1);
}

void Worker::feed_audio(EngineStream& s, std::span<const float> samples) noexcept {
  while (!samples.empty()) {
    release_due(s, false);
    const auto n = static_cast<std::size_t>(next_cut(s, samples.size()));
    s.pipeline.push_audio(samples.first(n));
    s.fed_samples += n;
    samples = samples.subspan(n);
    emit(s);
  }
  release_due(s, false);
}

void Worker::feed_gap(EngineStream& s, std::uint64_t samples) noexcept {
  while (samples > 0) {
    release_due(s, false);
    const std::uint64_t n = next_cut(s, samples);
    s.pipeline.push_gap(n);
    s.fed_samples += n;
    samples -= n;
    emit(s);
  }
  release_due(s, false);
}

void Worker::emit(EngineStream& s) noexcept {
  for (;;) {
    const std::size_t n = s.pipeline.pull_frames(frame_scratch_);
    if (n == 0) return;
    s.frames_out += n;
    const std::int64_t now = rt::steady_now_ns();
    std::uint64_t misses = 0;
    std::uint64_t dropped = 0;
    // The look-ahead these frames were released with (a latency control may have just changed it).
    const std::optional<double> lookahead = s.pipeline.latency();
    const std::int32_t lookahead_us = lookahead ? static_cast<std::int32_t>(std::llround(*lookahead * 1e6)) : -1;
    for (std::size_t i = 0; i < n; ++i) {
      Frame& f = frame_scratch_[i];
      f.stream = s.input.id();
      f.latency_us = lookahead_us;
      f.audio_arrival_ns = s.arrival_ns;
      f.emit_ns = now;
      // The wall time of t_k itself (the stream clock's least-delayed mapping), not of the
      // block that released it: the frame describes that instant, and the tags stay evenly
      // spaced however the blocks arrive.
      f.present_ns = s.clock.has_wall_mapping() ? s.clock.wall_ns(f.t) : 0;
      const std::int64_t latency = std::max<std::int64_t>(now - s.arrival_ns, 0);
      s.counters.latency.record(latency);
      if (latency > s.deadline_ns) {
        ++misses;
        misses_.push({s.arrival_ns, now});
      }
      for (sinks::SinkRunner* sink : sinks_)
        if (!sink->try_push(index_, f)) ++dropped;
    }
    // A long pass (a stream with seconds of audio queued at once) would otherwise fill the
    // sink queues before the end-of-pass ring: ring every kAnnounceEvery frames as well.
    unannounced_count_ += n;
    if (unannounced_count_ >= kAnnounceEvery) announce_frames();
    s.last_producer = index_;
    for (std::size_t k = 0; k < sinks_.size(); ++k) s.sink_marks[k] = sinks_[k]->queued(index_);
    auto& c = s.counters;
    c.frames.store(c.frames.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
    c.deadline_misses.store(c.deadline_misses.load(std::memory_order_relaxed) + misses,
                            std::memory_order_relaxed);
    c.frames_dropped.store(c.frames_dropped.load(std::memory_order_relaxed) + dropped,
                           std::memory_order_relaxed);
  }
}

void Worker::service(EngineStream& s) noexcept {
  if (s.finished) return;
  ++load_.services;
  // Read the end flag before draining: every block pushed before end_of_input() is then
  // visible below, so "ended and the ring is empty" really means all audio was taken.
  const bool ended = s.input.ended_.load(std::memory_order_acquire);
  take_controls(s);
  take_phonemes(s);
  release_due(s, false);
  // Take what was in flight when the service began (all of it once the input ended): a producer
  // refilling meanwhile cannot keep the worker on one stream; what it adds has marked the
  // stream again for the next pass.
  const std::uint64_t budget = ended ? UINT64_MAX : s.input.unconsumed_frames();
  ReadyStreams* const listener = s.input.listener_.load(std::memory_order_acquire);
  const std::uint32_t listener_slot = s.input.listener_slot_.load(std::memory_order_relaxed);
  const std::uint64_t low_water = s.input.listener_low_water_.load(std::memory_order_relaxed);
  bool listener_rung = false;
  for (std::uint64_t taken = 0; taken < budget;) {
    const rt::AudioChunk chunk = s.input.ring_.pop(audio_scratch_);
    if (chunk.frames == 0) break;
    taken += chunk.frames;
    // Phonemes queued before this chunk was pushed are visible now (the ring's acquire): take
    // them first, so a replayed phoneme is never late because of thread timing. Controls sent
    // meanwhile apply from here on (between two frames).
    take_controls(s);
    take_phonemes(s);
    s.arrival_ns = chunk.arrival_ns;
    const rt::ClockUpdate update = s.clock.observe(chunk.first_sample, chunk.frames, chunk.arrival_ns);
    if (update.gap_frames > 0) feed_gap(s, update.gap_frames);
    if (update.skip_frames < chunk.frames)
      feed_audio(s, std::span<const float>(audio_scratch_.data() + update.skip_frames,
                                           chunk.frames - update.skip_frames));
    s.input.consumed_frames_.fetch_add(chunk.frames, std::memory_order_release);
    s.last_block_frames = chunk.block_frames;
    // A waiting producer hears once per service, when the stream is down to its low-water mark
    // (the as-fast-as-possible replay asks at 0: once drained): it refills in one burst, not one
    // wake-up (a system call each side) per block.
    if (listener != nullptr && !listener_rung && s.input.unconsumed_frames() <= low_water) {
      listener->mark(listener_slot);
      listener_rung = true;
    }
  }
  if (ended) {
    finish(s, s.input.end_ns_.load(std::memory_order_relaxed));
  } else {
    set_wake_point(s);
  }
  publish_counters(s);
}

// Tells the producer from which sample on the stream needs this worker again: one block before
// the sample that releases its next frame. What comes before is only analysed and can wait to be
// analysed together (feed_audio cuts at the same samples either way, so frames are
// bit-identical). At most half the ring ahead, so a long look-ahead never lets the ring fill
// unheard.
void Worker::set_wake_point(EngineStream& s) noexcept {
  const std::uint64_t release = frame_release_sample(s, s.frames_out);
  const std::uint64_t need = release > s.fed_samples ? release - s.fed_samples : 1;
  // Woken one block early: the blocks before are analysed then, off the frame's critical path,
  // and the block that releases the frame finds only itself to analyse.
  const std::uint64_t early = need > s.last_block_frames ? need - s.last_block_frames : 1;
  const std::uint64_t ahead = std::min<std::uint64_t>(early, s.input.ring_.capacity_frames() / 2);
  const std::uint64_t wake_at = s.input.consumed_frames_.load(std::memory_order_relaxed) + ahead;
  s.input.wake_at_frames_.store(wake_at, std::memory_order_relaxed);
  // Pairs with the producer's fence (StreamInput::push_audio): a block it pushed without ringing
  // because it read the old wake point is seen here.
  std::atomic_thread_fence(std::memory_order_seq_cst);
  if (s.input.ring_.pushed_frames() >= wake_at) s.input.inbox_.mark(s.input.slot_);
}

// One doorbell per pass over the ready streams, not per frame: a sink thread that went to sleep
// between frames costs a futex wake each time (several microseconds in a VM; as fast as possible
// that was a fifth of the worker's time). A pass is short: what arrived since the last one; a
// long one rings every kAnnounceEvery frames too (emit), so it cannot fill a sink queue unheard.
void Worker::announce_frames() noexcept {
  if (unannounced_count_ == 0) return;
  unannounced_count_ = 0;
  ring_sinks();
}

void Worker::ring_sinks() noexcept {
  for (sinks::SinkRunner* sink : sinks_) sink->notify();
}

void Worker::finish(EngineStream& s, std::int64_t arrival_ns) noexcept {
  if (s.finished) return;
  take_controls(s);
  take_phonemes(s);
  release_due(s, true);
  s.arrival_ns = arrival_ns;
  s.pipeline.finish();
  emit(s);
  s.finished = true;
  publish_counters(s);
  s.counters.finished.store(true, std::memory_order_release);
  if (ReadyStreams* listener = s.input.listener_.load(std::memory_order_acquire))
    listener->mark(s.input.listener_slot_.load(std::memory_order_relaxed));
  finished_signal_.ring();
}

void Worker::publish_counters(EngineStream& s) noexcept {
  const PipelineCounters& p = s.pipeline.counters();
  auto& c = s.counters;
  c.gaps.store(s.clock.gap_count(), std::memory_order_relaxed);
  c.gap_frames.store(s.clock.gap_frames(), std::memory_order_relaxed);
  c.overlap_frames.store(s.clock.overlap_frames(), std::memory_order_relaxed);
  c.phonemes_accepted.store(p.phonemes_accepted, std::memory_order_relaxed);
  c.phonemes_rejected.store(p.phonemes_rejected, std::memory_order_relaxed);
  c.phonemes_late.store(p.phonemes_late, std::memory_order_relaxed);
  c.nonfinite_samples.store(p.nonfinite_samples, std::memory_order_relaxed);
  c.pulses_dropped.store(p.pulses_dropped, std::memory_order_relaxed);
}

}  // namespace jali::engine
