#include "runtime/audio/file_replay_source.h"

#include <algorithm>
#include <chrono>
#include <span>
#include <stdexcept>

#include "runtime/audio/device_error.h"
#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/wall_clock.h"

namespace jali::audio {

FileReplaySource::FileReplaySource(std::shared_ptr<const AudioClip> clip, ReplayConfig config)
    : clip_(std::move(clip)), config_(std::move(config)) {
  if (!clip_ || clip_->sample_rate <= 0)
    throw std::invalid_argument("file replay: needs a clip with a sample rate");
  if (config_.block_frames == 0) throw std::invalid_argument("file replay: block_frames must be > 0");
}

FileReplaySource::~FileReplaySource() { stop(); }

std::string FileReplaySource::description() const {
  return std::string("file replay (") + (config_.pacing == Pacing::RealTime ? "real time" : "as fast as possible") +
         ", " + std::to_string(clip_->sample_rate) + " Hz, " + std::to_string(clip_->samples.size()) +
         " samples)";
}

void FileReplaySource::start(BlockCallback on_block) {
  if (started_) throw DeviceError("file replay: already started (a source replays once)");
  callback_ = std::move(on_block);
  started_ = true;
  thread_ = std::thread([this] { run(); });
}

void FileReplaySource::stop() noexcept {
  stop_requested_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) {
    thread_.join();
  } else if (!finished_.load(std::memory_order_acquire)) {
    // Never started: nothing will be delivered, so waiting for the end must not hang.
    finished_.store(true, std::memory_order_release);
    finished_.notify_all();
  }
}

void FileReplaySource::wait_until_finished() const noexcept {
  finished_.wait(false, std::memory_order_acquire);
}

SourceStats FileReplaySource::stats() const noexcept {
  return {blocks_.load(std::memory_order_relaxed), frames_.load(std::memory_order_relaxed), 0, 0};
}

void FileReplaySource::run() noexcept {
  const std::span<const float> all(clip_->samples);
  const std::size_t block = config_.block_frames;
  const double rate = clip_->sample_rate;
  const std::int64_t start = rt::steady_now_ns();
  for (std::size_t first = 0; first < all.size(); first += block) {
    if (stop_requested_.load(std::memory_order_relaxed)) break;
    const std::size_t n = std::min(block, all.size() - first);
    if (config_.pacing == Pacing::RealTime) {
      const std::int64_t due = start + static_cast<std::int64_t>(static_cast<double>(first + n) / rate * 1e9);
      std::this_thread::sleep_until(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(due)));
    } else if (config_.has_room) {
      while (!config_.has_room(n)) {
        if (stop_requested_.load(std::memory_order_relaxed)) break;
        // The consumer is behind: wait a fraction of a block, not a busy spin.
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
      if (stop_requested_.load(std::memory_order_relaxed)) break;
    }
    {
      rt::RealtimeScope realtime;
      if (callback_) callback_(all.subspan(first, n), first, rt::steady_now_ns());
      blocks_.fetch_add(1, std::memory_order_relaxed);
      frames_.fetch_add(n, std::memory_order_relaxed);
    }
  }
  finished_.store(true, std::memory_order_release);
  finished_.notify_all();
}

}  // namespace jali::audio
