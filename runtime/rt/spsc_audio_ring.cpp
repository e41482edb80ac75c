#include "runtime/rt/spsc_audio_ring.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace jali::rt {

AudioRingConfig ring_config_for(int sample_rate, double buffered_seconds,
                                std::size_t min_block_frames) {
  if (sample_rate <= 0) throw std::invalid_argument("audio ring: sample rate must be > 0");
  if (!(buffered_seconds > 0.0) || buffered_seconds > 3600.0)
    throw std::invalid_argument("audio ring: buffered seconds must be in (0, 3600]");
  if (min_block_frames == 0) throw std::invalid_argument("audio ring: block size must be > 0");
  AudioRingConfig c;
  c.capacity_frames = static_cast<std::size_t>(std::ceil(sample_rate * buffered_seconds));
  // +1: a partly popped block still holds a header while the next ones arrive.
  c.max_blocks = (c.capacity_frames + min_block_frames - 1) / min_block_frames + 1;
  return c;
}

SpscAudioRing::SpscAudioRing(AudioRingConfig config) {
  if (config.capacity_frames == 0 || config.max_blocks == 0)
    throw std::invalid_argument("audio ring: capacity and block count must be > 0");
  constexpr std::size_t kMaxFrames = std::size_t{1} << 31;  // header stores frames in 32 bits
  if (config.capacity_frames > kMaxFrames || config.max_blocks > kMaxFrames)
    throw std::invalid_argument("audio ring: capacity " + std::to_string(config.capacity_frames) +
                                " frames is too large");
  const std::size_t samples = std::bit_ceil(config.capacity_frames);
  const std::size_t headers = std::bit_ceil(config.max_blocks);
  samples_ = std::make_unique<float[]>(samples);      // zeroed: touches every page now,
  headers_ = std::make_unique<Header[]>(headers);     // not on the audio thread later
  sample_mask_ = samples - 1;
  header_mask_ = headers - 1;
}

bool SpscAudioRing::try_push(std::span<const float> mono, std::uint64_t first_sample,
                             std::int64_t arrival_ns) noexcept {
  const std::size_t n = mono.size();
  if (n == 0) return true;
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  const std::uint64_t wpos = write_pos_.load(std::memory_order_relaxed);
  // Samples' room first, then headers: pop() frees the header before the samples, so the tail
  // seen here is at least as new as the read position.
  const std::uint64_t used = wpos - read_pos_.load(std::memory_order_acquire);
  const bool headers_full = head - tail_.load(std::memory_order_acquire) > header_mask_;
  if (headers_full || n > capacity_frames() - used) {
    dropped_blocks_.fetch_add(1, std::memory_order_relaxed);
    dropped_frames_.fetch_add(n, std::memory_order_relaxed);
    return false;
  }
  const std::size_t at = static_cast<std::size_t>(wpos) & sample_mask_;
  const std::size_t first_part = std::min(n, capacity_frames() - at);
  std::memcpy(&samples_[at], mono.data(), first_part * sizeof(float));
  if (first_part < n) std::memcpy(&samples_[0], mono.data() + first_part, (n - first_part) * sizeof(float));
  headers_[static_cast<std::size_t>(head) & header_mask_] =
      Header{first_sample, arrival_ns, wpos, static_cast<std::uint32_t>(n)};
  write_pos_.store(wpos + n, std::memory_order_relaxed);
  head_.store(head + 1, std::memory_order_release);
  pushed_blocks_.fetch_add(1, std::memory_order_relaxed);
  pushed_frames_.fetch_add(n, std::memory_order_relaxed);
  return true;
}

AudioChunk SpscAudioRing::pop(std::span<float> out) noexcept {
  const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
  if (out.empty() || tail == head_.load(std::memory_order_acquire)) return {};
  const Header h = headers_[static_cast<std::size_t>(tail) & header_mask_];
  const std::size_t left = h.frames - front_offset_;
  const std::size_t k = std::min(out.size(), left);
  const std::uint64_t from = h.storage_pos + front_offset_;
  const std::size_t at = static_cast<std::size_t>(from) & sample_mask_;
  const std::size_t first_part = std::min(k, capacity_frames() - at);
  std::memcpy(out.data(), &samples_[at], first_part * sizeof(float));
  if (first_part < k) std::memcpy(out.data() + first_part, &samples_[0], (k - first_part) * sizeof(float));

  AudioChunk chunk{k, h.first_sample + front_offset_, h.arrival_ns, k == left, h.frames};
  // The header is released before the samples: a producer that sees the samples' room (read_pos_,
  // what readable_frames() reports) then also sees the header free, so a push that a room check
  // allowed is never refused for want of a header. (The other order let one slip through under
  // ThreadSanitizer's scheduling.)
  if (chunk.block_end) {
    front_offset_ = 0;
    tail_.store(tail + 1, std::memory_order_release);
  } else {
    front_offset_ += static_cast<std::uint32_t>(k);
  }
  read_pos_.store(from + k, std::memory_order_release);
  return chunk;
}

std::size_t SpscAudioRing::readable_frames() const noexcept {
  // write_pos_ is stored before head_ is released, so this may count a block whose header is
  // not yet visible: an estimate for scheduling, pop() is the truth.
  return static_cast<std::size_t>(write_pos_.load(std::memory_order_acquire) -
                                  read_pos_.load(std::memory_order_acquire));
}

AudioRingStats SpscAudioRing::stats() const noexcept {
  return {pushed_blocks_.load(std::memory_order_relaxed), pushed_frames_.load(std::memory_order_relaxed),
          dropped_blocks_.load(std::memory_order_relaxed), dropped_frames_.load(std::memory_order_relaxed)};
}

}  // namespace jali::rt
