#pragma once
// The producer face of one engine stream: what an audio thread and the phoneme ingest call.
//
// Threads:
//   push_audio  - the stream's single audio producer (device callback, file replay). Real-time
//                 safe: one SPSC ring push and a doorbell ring; never allocates, locks or blocks.
//                 The doorbell rings only when the worker has something to do with the audio:
//                 when it reaches the worker's wake point (wake_at_frames: one block before the
//                 sample that releases the stream's next frame), or breaks the stream's sample
//                 sequence (a gap, an overlap, the first block). Blocks short of it wait in the
//                 ring and are analysed together: the stream's state is brought into the caches
//                 about twice per frame, not once per block, and the frame is as punctual.
//                 A producer that waits for the worker (in_flight_frames, a consumption
//                 listener) is answered at once instead.
//                 A block that does not fit is dropped and counted; the gap it leaves in the
//                 stream's sample indices advances media time (later phonemes keep their place).
//   push_phoneme - any ingest thread (bounded queue; full = dropped and counted).
//   push_control - any thread: a live control (JA/LI override, latency, mute) the worker applies
//                 between two frames (bounded queue; full = dropped and counted).
//   end_of_input - the audio producer, after its last push_audio: the stream then finishes
//                 (everything pending becomes final) once the worker has taken all of it.
//   in_flight_frames / set_consumption_listener - for producers that may wait (file replay as
//                 fast as possible: it keeps a bounded amount of audio ahead of the worker).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

#include "coarticulation/vocabulary/phoneme.h"
#include "runtime/audio/audio_source.h"
#include "runtime/engine/control_queue.h"
#include "runtime/engine/phoneme_queue.h"
#include "runtime/engine/stream_control.h"
#include "runtime/engine/ready_streams.h"
#include "runtime/rt/wakeup.h"
#include "runtime/rt/spsc_audio_ring.h"

namespace jali::engine {

class StreamInput {
 public:
  // Control thread (the engine makes these). `worker_inbox` is the owning worker's inbox; this
  // stream takes a slot in it, marked after every hand-over the worker must act on (see push_audio).
  StreamInput(std::uint32_t id, int sample_rate, rt::AudioRingConfig ring, std::size_t phoneme_capacity,
              std::size_t control_capacity, ReadyStreams& worker_inbox);
  StreamInput(const StreamInput&) = delete;
  StreamInput& operator=(const StreamInput&) = delete;

  std::uint32_t id() const noexcept { return id_; }
  std::uint32_t inbox_slot() const noexcept { return slot_; }
  int sample_rate() const noexcept { return sample_rate_; }

  // Audio producer only. `first_sample` = stream index of mono[0] (jumps forward over lost
  // audio); `arrival_ns` = steady_clock time the block reached us. False: dropped (ring full).
  bool push_audio(std::span<const float> mono, std::uint64_t first_sample, std::int64_t arrival_ns) noexcept;
  // A BlockCallback for an audio::AudioSource that calls push_audio (allocation-free).
  audio::BlockCallback block_callback() noexcept;

  // Any ingest thread. release_sample: see TimedPhoneme (0 = use on arrival). False: dropped.
  bool push_phoneme(const PhonemeEvent& event, std::uint64_t release_sample = 0) noexcept;
  // Any ingest thread: a tentative phoneme (VoicePipeline::push_tentative), released like a
  // final one. `first` starts a new set. False: dropped.
  bool push_tentative(const PhonemeEvent& event, bool first, std::uint64_t release_sample = 0) noexcept;
  // Any thread. Never blocks; false: dropped (queue full). The value is checked by the worker
  // (out of range: rejected and counted in StreamStats::controls_rejected).
  bool push_control(const StreamControl& control) noexcept;

  // Audio producer, after its last block. `now_ns`: when it ended (steady_clock).
  void end_of_input(std::int64_t now_ns) noexcept;

  // Any thread: samples pushed that the worker has not consumed yet. A caller is taken to be
  // waiting for that to fall (a producer bounding how far ahead it runs, a test draining the
  // stream), so when it is not 0 this also asks the worker to take them now instead of at the
  // next wake point (one atomic OR; a doorbell ring only if the stream was not marked).
  std::uint64_t in_flight_frames() noexcept;
  // Any thread: in_flight_frames() without asking for a service. For a producer with a
  // consumption listener: each of its blocks already asked (push_audio).
  std::uint64_t unconsumed_frames() const noexcept;
  // `slot` of `listener` is marked by the worker when it consumed some of this stream's audio and
  // no more than `low_water_frames` remain in flight, and when the stream finished (nullptr:
  // none; default: after every consumption). A producer feeding many streams then visits only
  // the ones that drained, not all of them at every wake.
  void set_consumption_listener(ReadyStreams* listener, std::uint32_t slot = 0,
                                std::uint64_t low_water_frames = UINT64_MAX) noexcept {
    listener_low_water_.store(low_water_frames, std::memory_order_relaxed);
    listener_slot_.store(slot, std::memory_order_relaxed);
    listener_.store(listener, std::memory_order_release);
  }

  const rt::SpscAudioRing& ring() const noexcept { return ring_; }
  const PhonemeQueue& phonemes() const noexcept { return phonemes_; }
  const ControlQueue& controls() const noexcept { return controls_; }

 private:
  friend class Worker;

  std::uint32_t id_;
  int sample_rate_;
  rt::SpscAudioRing ring_;
  PhonemeQueue phonemes_;
  ControlQueue controls_;
  ReadyStreams& inbox_;
  std::uint32_t slot_;  // in inbox_
  std::atomic<ReadyStreams*> listener_{nullptr};
  std::atomic<std::uint32_t> listener_slot_{0};
  std::atomic<std::uint64_t> listener_low_water_{UINT64_MAX};

  std::atomic<std::uint64_t> consumed_frames_{0};  // worker-written
  // Worker-written: ring the worker once the ring's pushed_frames reach this (0: every block).
  std::atomic<std::uint64_t> wake_at_frames_{0};
  std::uint64_t next_first_sample_ = UINT64_MAX;  // producer-private: where the next block starts
  std::atomic<bool> ended_{false};
  std::atomic<std::int64_t> end_ns_{0};
};

}  // namespace jali::engine
