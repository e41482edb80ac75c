#pragma once
// Bounded single-producer/single-consumer queue of mono audio blocks (float samples plus, per
// block, the index of its first sample in the stream and its arrival wall time), built of two
// rt::SpscRing: one of samples, one of block headers.
//
// Threads: producer = the audio thread (device callback or file replay), consumer = the engine
// worker that owns the stream (or a device callback, for playback). The producer copies a
// block's samples, then pushes its header; the header ring's release/acquire hand-over makes
// both visible to the consumer. The consumer releases a header before the samples it covers.
//
// Overflow policy: a block that does not fit (samples or headers) is dropped whole by the
// producer and counted (dropped_blocks, dropped_frames); nothing waits. Because every block
// carries its first-sample index, the consumer sees a dropped block as a gap in media time
// (StreamClock), never as a shift of later audio.
//
// Capacity is fixed at construction (see ring_config_for: sample rate × buffered seconds);
// try_push and pop never allocate, lock, or block. Blocks may have any size up to
// capacity_frames(), so a device that changes its callback size costs no memory.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

#include "runtime/rt/spsc_ring.h"

namespace jali::rt {

struct AudioRingConfig {
  std::size_t capacity_frames = 0;  // samples held at most; rounded up to a power of two, > 0
  std::size_t max_blocks = 0;       // block headers held at most; rounded up to a power of two, > 0
};

// Capacity from rate × budget: room for `buffered_seconds` of audio at `sample_rate`, in blocks
// no smaller than `min_block_frames` (headers sized so samples, not headers, run out first).
// Throws std::invalid_argument for a rate <= 0, seconds <= 0 or min_block_frames == 0.
AudioRingConfig ring_config_for(int sample_rate, double buffered_seconds,
                                std::size_t min_block_frames);

// What pop() copied: `frames` contiguous samples starting at stream index `first_sample`,
// from a block that arrived at `arrival_ns` (steady_clock). frames == 0: the ring was empty.
struct AudioChunk {
  std::size_t frames = 0;
  std::uint64_t first_sample = 0;
  std::int64_t arrival_ns = 0;
  bool block_end = false;  // these samples end their block (the next chunk may follow a gap)
  std::size_t block_frames = 0;  // the whole block's size, as pushed
};

// Counters written by the producer, readable from any thread (relaxed: statistics only).
struct AudioRingStats {
  std::uint64_t pushed_blocks = 0;
  std::uint64_t pushed_frames = 0;
  std::uint64_t dropped_blocks = 0;
  std::uint64_t dropped_frames = 0;
};

class SpscAudioRing {
 public:
  // Allocates the storage (control thread). Throws std::invalid_argument for zero sizes.
  explicit SpscAudioRing(AudioRingConfig config);
  SpscAudioRing(const SpscAudioRing&) = delete;
  SpscAudioRing& operator=(const SpscAudioRing&) = delete;

  std::size_t capacity_frames() const noexcept { return samples_.capacity(); }
  std::size_t max_blocks() const noexcept { return headers_.capacity(); }

  // Producer thread only. Copies `mono` as one block. Returns false, and counts a drop, when
  // the block does not fit whole (or is larger than the ring). An empty span is a no-op (true).
  bool try_push(std::span<const float> mono, std::uint64_t first_sample,
                std::int64_t arrival_ns) noexcept;

  // Consumer thread only. Copies up to out.size() samples of the oldest block into `out`
  // (never across a block boundary, so a chunk is always contiguous in media time).
  AudioChunk pop(std::span<float> out) noexcept;

  // Consumer thread only: samples published and not yet popped.
  std::size_t readable_frames() const noexcept;

  AudioRingStats stats() const noexcept;
  // Any thread: samples pushed so far (the producer's own count, published before the push).
  std::uint64_t pushed_frames() const noexcept { return pushed_frames_.load(std::memory_order_relaxed); }

 private:
  struct Header {
    std::uint64_t first_sample;
    std::int64_t arrival_ns;
    std::uint32_t frames;
  };

  SpscRing<float> samples_;
  SpscRing<Header> headers_;

  // Producer-owned counters (written only by the producer).
  alignas(64) std::atomic<std::uint64_t> pushed_blocks_{0};
  std::atomic<std::uint64_t> pushed_frames_{0};
  std::atomic<std::uint64_t> dropped_blocks_{0};
  std::atomic<std::uint64_t> dropped_frames_{0};

  // Consumer-private: how many samples of the oldest block were already popped.
  alignas(64) std::uint32_t front_offset_ = 0;
};

}  // namespace jali::rt
