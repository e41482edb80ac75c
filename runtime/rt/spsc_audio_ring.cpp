#include "runtime/rt/spsc_audio_ring.h"

#include <algorithm>
#include <bit>
#include <cmath>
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

namespace {

AudioRingConfig checked(AudioRingConfig config) {
  if (config.capacity_frames == 0 || config.max_blocks == 0)
    throw std::invalid_argument("audio ring: capacity and block count must be > 0");
  constexpr std::size_t kMaxFrames = std::size_t{1} << 31;  // a header stores frames in 32 bits
  if (config.capacity_frames > kMaxFrames || config.max_blocks > kMaxFrames)
    throw std::invalid_argument("audio ring: capacity " + std::to_string(config.capacity_frames) +
                                " frames is too large");
  return config;
}

}  // namespace

SpscAudioRing::SpscAudioRing(AudioRingConfig config)
    : samples_(std::bit_ceil(checked(config).capacity_frames)), headers_(std::bit_ceil(config.max_blocks)) {}

bool SpscAudioRing::try_push(std::span<const float> mono, std::uint64_t first_sample,
                             std::int64_t arrival_ns) noexcept {
  const std::size_t n = mono.size();
  if (n == 0) return true;
  // Samples' room first, then headers': pop() frees the header before the samples, so the
  // headers' room seen here is at least as new as the samples'.
  if (n > samples_.free_space() || headers_.free_space() == 0) {
    dropped_blocks_.fetch_add(1, std::memory_order_relaxed);
    dropped_frames_.fetch_add(n, std::memory_order_relaxed);
    return false;
  }
  samples_.try_push(mono);  // both fit: only the producer fills them
  headers_.try_push(Header{first_sample, arrival_ns, static_cast<std::uint32_t>(n)});
  pushed_blocks_.fetch_add(1, std::memory_order_relaxed);
  pushed_frames_.fetch_add(n, std::memory_order_relaxed);
  return true;
}

AudioChunk SpscAudioRing::pop(std::span<float> out) noexcept {
  const Header* front = out.empty() ? nullptr : headers_.front();
  if (front == nullptr) return {};
  const Header h = *front;
  const std::size_t left = h.frames - front_offset_;
  const std::size_t k = std::min(out.size(), left);
  const AudioChunk chunk{k, h.first_sample + front_offset_, h.arrival_ns, k == left, h.frames};
  // The header is released before the samples: a producer that sees the samples' room (what
  // readable_frames() reports) then also sees the header free, so a push that a room check
  // allowed is never refused for want of a header. (The other order let one slip through under
  // ThreadSanitizer's scheduling.)
  if (chunk.block_end) {
    front_offset_ = 0;
    Header released;
    headers_.try_pop(released);
  } else {
    front_offset_ += static_cast<std::uint32_t>(k);
  }
  samples_.pop(out.first(k));
  return chunk;
}

std::size_t SpscAudioRing::readable_frames() const noexcept {
  // The samples are pushed before their header, so this may count a block whose header is not
  // yet visible: an estimate for scheduling, pop() is the truth.
  return static_cast<std::size_t>(samples_.pushed() - samples_.popped());
}

AudioRingStats SpscAudioRing::stats() const noexcept {
  return {pushed_blocks_.load(std::memory_order_relaxed), pushed_frames_.load(std::memory_order_relaxed),
          dropped_blocks_.load(std::memory_order_relaxed), dropped_frames_.load(std::memory_order_relaxed)};
}

}  // namespace jali::rt
