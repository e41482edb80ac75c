#pragma once
// Sound output for `jali say`, with a playback clock: which steady_clock instant a given sample
// of the queued audio reaches the device's output (the DAC, or JACK's output ports), the
// backend's reported output latency included. PortAudio or RtAudio; mono audio is copied to
// up to two output channels.
//
//   control thread --try_queue()--> [SpscAudioRing, ring_seconds] --> device callback
//     never blocks: a block that does not fit is refused (try again later); an empty ring plays
//     silence (counted as idle samples, not an error: between utterances it is the normal case).
//
// The clock. The callback counts the samples it has written (output index n). It estimates the
// steady time at which output index 0 leaves the device as callback time + output latency -
// n / rate, and takes the median estimate of the last 32 callbacks (robust to late wake-ups
// and to bursts that run ahead of real time); the first 64 callbacks (device start-up) are not
// used, and start() waits for them.
// It also records, for the queued audio it plays, output index - queue index, so a sample
// queued at queue index q reaches the listener at origin + (q + offset) / rate; the offset
// changes only when the ring ran empty (silence was inserted).
//
// Threads: construction, start(), stop(), try_queue() and the clock queries on one control
// thread (try_queue is the ring's only producer); the callback on the backend's audio thread
// (the ring's only consumer; it never allocates, locks or blocks). Queries are atomics.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "runtime/audio/devices.h"

namespace jali {

struct PlaybackConfig {
  audio::AudioBackend backend = audio::AudioBackend::PortAudio;
  std::string device;              // "" = the first output device; else index or name (as --device)
  int sample_rate = 0;             // Hz; 0 = the device's default rate (JACK: the server's)
  std::size_t block_frames = 256;  // frames per callback asked of the device
  double ring_seconds = 2.0;       // audio queued ahead of the device at most
  std::string client_name = "jali-say";  // JACK client name
};

// Finds an output device (output_channels > 0): "" the first one, "N" index N, or the name
// (exact, "api: name", or a unique case-insensitive substring). Throws DeviceError listing
// the output devices.
audio::DeviceInfo find_output_device(const std::vector<audio::DeviceInfo>& devices,
                                     const std::string& selector);

class AudioPlayback {
 public:
  // Lists devices, opens the output stream (not started). Throws audio::DeviceError.
  explicit AudioPlayback(const PlaybackConfig& config);
  ~AudioPlayback();
  AudioPlayback(const AudioPlayback&) = delete;
  AudioPlayback& operator=(const AudioPlayback&) = delete;

  void start();         // throws DeviceError
  void stop() noexcept; // returns after the last callback

  int sample_rate() const noexcept { return rate_; }
  double output_latency() const noexcept { return latency_s_; }  // seconds, as the backend says
  std::string description() const { return description_; }

  // Queues `samples` (at sample_rate()) after everything queued before. Returns how many were
  // taken (whole blocks of up to 1024; 0 when the ring is full). Control thread only.
  std::size_t try_queue(std::span<const float> samples) noexcept;
  // Samples queued so far: the queue index the next try_queue() starts at.
  std::uint64_t queued() const noexcept { return queued_; }
  // Queue index up to which the device has taken audio (exclusive).
  std::uint64_t consumed() const noexcept;
  // Steady-clock ns at which queue index q reaches the output, once the callback has started
  // playing audio at or before q (consumed() > q_start of its utterance); nullopt before.
  std::optional<std::int64_t> presentation_ns(std::uint64_t q) const noexcept;

  struct Stats {
    std::uint64_t callbacks = 0;
    std::uint64_t output_samples = 0;  // written to the device, silence included
    std::uint64_t idle_samples = 0;    // silence written because nothing was queued
    std::uint64_t refused_blocks = 0;  // try_queue found the ring full
  };
  Stats stats() const noexcept;

  struct Core;  // shared with the backend callbacks (audio_playback.cpp)

 private:
  struct Backend;
  std::unique_ptr<Core> core_;
  std::unique_ptr<Backend> backend_;
  int rate_ = 0;
  double latency_s_ = 0.0;
  std::string description_;
  std::uint64_t queued_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace jali
