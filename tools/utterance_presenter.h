#pragma once
// `jali say`'s clock (docs/tts.md): one utterance's audio goes to the speaker, and each of its
// frames is emitted when its sound plays (the playback clock, device output latency included),
// --latency ms earlier, and published over OSC with that presentation time. Without a device
// the frames follow the steady clock (with --osc) or are only collected (files only).
//
// Threads: the command's main thread; the device callback and the publisher thread are the
// playback's and the publisher's own.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "coarticulation/vocabulary/frame.h"
#include "runtime/sinks/publisher.h"
#include "runtime/audio/audio_playback.h"

namespace jali::cli {

struct PresentedCounts {
  std::uint64_t late_frames = 0;     // published more than a frame period after they were due
  std::uint64_t dropped_frames = 0;  // the publisher's queue was full
  double worst_late_ms = 0.0;
};

class UtterancePresenter {
 public:
  // `playback` and `publisher` may be null (--no-play, no --osc); both outlive this object.
  // `interrupted` is polled between frames: true ends the utterance at once.
  UtterancePresenter(AudioPlayback* playback, sinks::Publisher* publisher, double latency_ms, double fps,
                     std::function<bool()> interrupted);

  // Plays `samples` (mono at `sample_rate`) and emits `frames` (t from 0 within the utterance)
  // on its clock; returns after the utterance finished playing. Each emitted frame is appended
  // to `emitted` with its index shifted by `first_index`, its time by `start_seconds`, and its
  // emit time set.
  void present(std::span<const float> samples, int sample_rate, std::span<const Frame> frames,
               std::uint64_t first_index, double start_seconds, std::vector<Frame>& emitted);

  const PresentedCounts& counts() const noexcept { return counts_; }

 private:
  // When the sound at `t` (utterance seconds) plays; nullopt while that is not known yet
  // (the device has not started on this utterance); 0 when nothing paces the frames.
  std::optional<std::int64_t> due_ns(double t, std::uint64_t queue_start, std::int64_t steady_start) const;
  void queue_audio(std::span<const float> device_audio, std::size_t& queued);
  void publish(const Frame& frame, std::int64_t due, std::int64_t lead);

  AudioPlayback* playback_;
  sinks::Publisher* publisher_;
  double latency_ms_;
  double fps_;
  std::function<bool()> interrupted_;
  PresentedCounts counts_;
};

}  // namespace jali::cli
