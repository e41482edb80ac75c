#include "tools/utterance_presenter.h"

#include <algorithm>
#include <chrono>
#include <thread>
#include <utility>

#include "analysis/resampler.h"
#include "runtime/rt/wall_clock.h"

namespace jali::cli {

namespace {

void sleep_until_ns(std::int64_t t) {
  const std::int64_t d = t - rt::steady_now_ns();
  if (d > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(d, 5'000'000)));
}

}  // namespace

UtterancePresenter::UtterancePresenter(AudioPlayback* playback, sinks::Publisher* publisher, double latency_ms,
                                       double fps, std::function<bool()> interrupted)
    : playback_(playback),
      publisher_(publisher),
      latency_ms_(latency_ms),
      fps_(fps),
      interrupted_(std::move(interrupted)) {}

std::optional<std::int64_t> UtterancePresenter::due_ns(double t, std::uint64_t queue_start,
                                                       std::int64_t steady_start) const {
  if (playback_) {
    if (playback_->consumed() <= queue_start) return std::nullopt;
    return playback_->presentation_ns(queue_start +
                                      static_cast<std::uint64_t>(t * playback_->sample_rate() + 0.5));
  }
  if (publisher_) return steady_start + static_cast<std::int64_t>(t * 1e9);
  return 0;  // nothing to pace: files only
}

void UtterancePresenter::queue_audio(std::span<const float> device_audio, std::size_t& queued) {
  if (playback_ && queued < device_audio.size()) queued += playback_->try_queue(device_audio.subspan(queued));
}

void UtterancePresenter::publish(const Frame& frame, std::int64_t due, std::int64_t lead) {
  const double late_ms = static_cast<double>(frame.emit_ns - (due - lead)) / 1e6;
  if (late_ms > 1000.0 / fps_) ++counts_.late_frames;
  counts_.worst_late_ms = std::max(counts_.worst_late_ms, late_ms);
  if (!publisher_->submit(frame, due)) ++counts_.dropped_frames;
}

void UtterancePresenter::present(std::span<const float> samples, int sample_rate,
                                 std::span<const Frame> frames, std::uint64_t first_index,
                                 double start_seconds, std::vector<Frame>& emitted) {
  std::vector<float> device_audio;
  std::uint64_t queue_start = 0;
  std::size_t queued = 0;
  if (playback_) {
    device_audio = resample_clip(samples, sample_rate, playback_->sample_rate());
    queue_start = playback_->queued();
  }
  const std::int64_t steady_start = rt::steady_now_ns() + 50'000'000;  // --no-play: a little ahead, as a device would be
  const auto lead = static_cast<std::int64_t>(latency_ms_ * 1e6);
  for (std::size_t k = 0; k < frames.size() && !interrupted_();) {
    queue_audio(device_audio, queued);
    const double t = frames[k].t.seconds;
    const std::optional<std::int64_t> due = due_ns(t, queue_start, steady_start);
    if (!due || rt::steady_now_ns() < *due - lead) {
      if (due)
        sleep_until_ns(*due - lead);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    Frame f = frames[k];
    f.index += first_index;
    f.t = MediaTime{start_seconds + t};
    f.emit_ns = rt::steady_now_ns();
    if (publisher_) publish(f, *due, lead);
    emitted.push_back(f);
    ++k;
  }
  // Let the utterance finish playing before the next one (its audio is the clock).
  while (playback_ && !interrupted_() && playback_->consumed() < queue_start + device_audio.size()) {
    queue_audio(device_audio, queued);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace jali::cli
