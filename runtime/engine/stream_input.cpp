#include "runtime/engine/stream_input.h"

namespace jali::engine {

StreamInput::StreamInput(std::uint32_t id, int sample_rate, rt::AudioRingConfig ring,
                         std::size_t phoneme_capacity, std::size_t control_capacity,
                         ReadyStreams& worker_inbox)
    : id_(id), sample_rate_(sample_rate), ring_(ring), phonemes_(phoneme_capacity),
      controls_(control_capacity), inbox_(worker_inbox), slot_(worker_inbox.add_slot()) {}

bool StreamInput::push_audio(std::span<const float> mono, std::uint64_t first_sample,
                             std::int64_t arrival_ns) noexcept {
  const bool ok = ring_.try_push(mono, first_sample, arrival_ns);
  if (!ok) return false;
  // A block that does not continue the last one moves the stream's clock (a gap is fed as
  // silence, an overlap skipped), and so the release point the worker computed: it wakes it.
  const bool continues = first_sample == next_first_sample_;
  next_first_sample_ = first_sample + mono.size();
  // Pairs with the worker's fence after it stores a new wake point (Worker::set_wake_point):
  // either this load sees the new point or the worker sees this block, so none is overlooked.
  std::atomic_thread_fence(std::memory_order_seq_cst);
  // A producer that waits for consumption (file replay as fast as possible) may stop short of
  // the wake point: it is answered every block.
  if (!continues || ring_.pushed_frames() >= wake_at_frames_.load(std::memory_order_relaxed) ||
      listener_.load(std::memory_order_relaxed) != nullptr)
    inbox_.mark(slot_, arrival_ns);  // the producer stamped arrival with the clock just now
  return true;
}

audio::BlockCallback StreamInput::block_callback() noexcept {
  // Captures one pointer: fits std::function's small buffer, so no allocation per copy.
  return [this](std::span<const float> mono, std::uint64_t first_sample, std::int64_t arrival_ns) {
    push_audio(mono, first_sample, arrival_ns);
  };
}

bool StreamInput::push_phoneme(const PhonemeEvent& event, std::uint64_t release_sample) noexcept {
  const bool ok = phonemes_.try_push(TimedPhoneme{event, release_sample});
  if (ok) inbox_.mark(slot_);
  return ok;
}

bool StreamInput::push_tentative(const PhonemeEvent& event, bool first,
                                 std::uint64_t release_sample) noexcept {
  const auto kind = first ? PhonemeKind::TentativeFirst : PhonemeKind::Tentative;
  const bool ok = phonemes_.try_push(TimedPhoneme{event, release_sample, kind});
  if (ok) inbox_.mark(slot_);
  return ok;
}

bool StreamInput::push_control(const StreamControl& control) noexcept {
  const bool ok = controls_.try_push(control);
  if (ok) inbox_.mark(slot_);
  return ok;
}

void StreamInput::end_of_input(std::int64_t now_ns) noexcept {
  end_ns_.store(now_ns, std::memory_order_relaxed);
  ended_.store(true, std::memory_order_release);
  inbox_.mark(slot_);
}

std::uint64_t StreamInput::unconsumed_frames() const noexcept {
  const std::uint64_t pushed = ring_.pushed_frames();
  const std::uint64_t consumed = consumed_frames_.load(std::memory_order_acquire);
  return pushed > consumed ? pushed - consumed : 0;
}

std::uint64_t StreamInput::in_flight_frames() noexcept {
  const std::uint64_t n = unconsumed_frames();
  if (n > 0) inbox_.mark(slot_);
  return n;
}

}  // namespace jali::engine
