#pragma once
// Replays an AudioClip through the same path as a capture device: fixed-size mono blocks
// delivered to the BlockCallback on the source's own thread, inside a RealtimeScope.
//
// Pacing::RealTime: block k is delivered when steady_clock reaches start + (k+1)·block/rate,
// i.e. when a device would have finished capturing it (sleep_until between blocks, outside the
// real-time scope; sleeps never accumulate drift because deadlines are absolute).
// Pacing::AsFastAsPossible: blocks back to back. With `has_room` set, the replay thread asks it
// before each block and waits (yielding, outside the real-time scope) until it says yes, so an
// offline run through a bounded ring loses nothing (a sleep of 100 µs per retry); without it, a full ring drops and counts as
// it would for a device.
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "runtime/audio/audio_source.h"
#include "coarticulation/vocabulary/audio_clip.h"

namespace jali::audio {

enum class Pacing { RealTime, AsFastAsPossible };

struct ReplayConfig {
  std::size_t block_frames = 256;  // > 0
  Pacing pacing = Pacing::RealTime;
  // Only with AsFastAsPossible: may the next block of `frames` samples be delivered now?
  // Called on the replay thread; must be thread-safe with respect to the consumer.
  std::function<bool(std::size_t frames)> has_room;
};

class FileReplaySource final : public AudioSource {
 public:
  // Throws std::invalid_argument for a null/empty-rate clip or block_frames == 0.
  FileReplaySource(std::shared_ptr<const AudioClip> clip, ReplayConfig config);
  ~FileReplaySource() override;
  FileReplaySource(const FileReplaySource&) = delete;
  FileReplaySource& operator=(const FileReplaySource&) = delete;

  // Starts the replay thread. A source replays once: start() after finishing throws.
  void start(BlockCallback on_block) override;
  // Asks the thread to end after its current block and joins it.
  void stop() noexcept override;
  int sample_rate() const noexcept override { return clip_->sample_rate; }
  int source_channels() const noexcept override { return clip_->source_channels; }
  std::string description() const override;
  SourceStats stats() const noexcept override;
  // True once the replay thread is done: every block delivered, or stopped.
  bool finished() const noexcept override { return finished_.load(std::memory_order_acquire); }

  // Control thread: blocks until the last block was delivered or stop() was called.
  void wait_until_finished() const noexcept;

 private:
  void run() noexcept;

  std::shared_ptr<const AudioClip> clip_;
  ReplayConfig config_;
  BlockCallback callback_;
  std::thread thread_;
  bool started_ = false;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> finished_{false};
  std::atomic<std::uint64_t> blocks_{0};
  std::atomic<std::uint64_t> frames_{0};
};

}  // namespace jali::audio
