#pragma once
// Capture from a PortAudio input device (any host API PortAudio was built with: ALSA, JACK,
// PulseAudio via ALSA, ...). Float32 interleaved, down-mixed to mono in the callback.
#include <memory>
#include <string>

#include "runtime/audio/audio_source.h"
#include "runtime/audio/capture_core.h"
#include "runtime/audio/devices.h"

namespace jali::audio {

class PortAudioSource final : public AudioSource {
 public:
  // Initialises PortAudio (reference-counted by PortAudio), re-finds `device` by host API and
  // name (indices can change from one run to the next), checks the format and opens the stream.
  // Throws DeviceError with PortAudio's reason. Not started.
  PortAudioSource(const DeviceInfo& device, const CaptureConfig& config);
  ~PortAudioSource() override;
  PortAudioSource(const PortAudioSource&) = delete;
  PortAudioSource& operator=(const PortAudioSource&) = delete;

  void start(BlockCallback on_block) override;
  void stop() noexcept override;
  int sample_rate() const noexcept override { return sample_rate_; }
  int source_channels() const noexcept override { return core_.channels(); }
  std::string description() const override { return description_; }
  SourceStats stats() const noexcept override { return core_.stats(); }

 private:
  struct Session;  // Pa_Initialize / Pa_Terminate
  std::unique_ptr<Session> session_;
  void* stream_ = nullptr;  // PaStream*
  CaptureCore core_;
  int sample_rate_ = 0;
  bool running_ = false;
  std::string description_;
};

}  // namespace jali::audio
