#include "runtime/audio/rtaudio_source.h"

#include <RtAudio.h>

#include <algorithm>
#include <atomic>

#include "runtime/audio/device_error.h"
#include "runtime/audio/library_logs.h"

namespace jali::audio {

namespace {

std::atomic<std::uint64_t> g_stream_errors{0};

// Without an error callback RtAudio 5 throws from its own threads (std::terminate); with it,
// errors after openStream are reported here. May run on RtAudio's thread: count only.
void on_error(RtAudioError::Type, const std::string&) {
  g_stream_errors.fetch_add(1, std::memory_order_relaxed);
}

int on_audio(void*, void* input, unsigned int frames, double stream_time, RtAudioStreamStatus status,
             void* user) {
  auto* core = static_cast<CaptureCore*>(user);
  core->deliver(static_cast<const float*>(input), frames, (status & RTAUDIO_INPUT_OVERFLOW) != 0,
                stream_time);
  return 0;
}

}  // namespace

std::uint64_t RtAudioSource::stream_errors() noexcept {
  return g_stream_errors.load(std::memory_order_relaxed);
}

RtAudioSource::RtAudioSource(const DeviceInfo& device, const CaptureConfig& config) {
  quiet_audio_library_logs();
  const RtAudio::Api api = RtAudio::getCompiledApiByName(device.host_api);
  if (api == RtAudio::UNSPECIFIED)
    throw DeviceError("RtAudio: this build has no '" + device.host_api + "' API");
  try {
    audio_ = std::make_unique<RtAudio>(api);
    audio_->showWarnings(false);
    // Re-find the device by name within its API (ids can change from one run to the next).
    const unsigned count = audio_->getDeviceCount();
    int id = -1;
    RtAudio::DeviceInfo info;
    for (unsigned i = 0; i < count; ++i) {
      RtAudio::DeviceInfo d = audio_->getDeviceInfo(i);
      if (!d.probed || d.name != device.name) continue;
      if (id < 0 || static_cast<int>(i) == device.backend_id) {
        id = static_cast<int>(i);
        info = d;
      }
    }
    if (id < 0)
      throw DeviceError("RtAudio: input device '" + device.name + "' (" + device.host_api + ") is gone");

    const int max_in = static_cast<int>(info.inputChannels);
    const int channels = config.channels > 0 ? config.channels : std::min(max_in, 32);
    if (channels < 1 || channels > max_in)
      throw DeviceError("RtAudio: device '" + device.name + "' has " + std::to_string(max_in) +
                        " input channels, asked for " + std::to_string(channels));
    sample_rate_ = config.sample_rate > 0 ? config.sample_rate
                                          : static_cast<int>(info.preferredSampleRate);
    if (sample_rate_ < 16000 || sample_rate_ > 48000)
      throw DeviceError("RtAudio: device '" + device.name + "' would capture at " +
                        std::to_string(sample_rate_) + " Hz; the runtime takes 16000..48000 Hz");

    RtAudio::StreamParameters in;
    in.deviceId = static_cast<unsigned>(id);
    in.nChannels = static_cast<unsigned>(channels);
    in.firstChannel = 0;
    RtAudio::StreamOptions options;
    options.streamName = config.client_name.empty() ? "jali" : config.client_name;
    unsigned frames = static_cast<unsigned>(config.block_frames > 0 ? config.block_frames : 256);
    audio_->openStream(nullptr, &in, RTAUDIO_FLOAT32, static_cast<unsigned>(sample_rate_), &frames,
                       &on_audio, &core_, &options, &on_error);
    // RtAudio may have changed `frames` (JACK: the server's period); no callback runs before
    // startStream, so the scratch can be sized now.
    core_.prepare(sample_rate_, channels, std::max<std::size_t>(frames, 1024));
    description_ = "rtaudio: " + device.name + " (" + device.host_api + ", " +
                   std::to_string(channels) + " ch, " + std::to_string(sample_rate_) + " Hz)";
  } catch (const RtAudioError& e) {
    throw DeviceError(std::string("RtAudio: cannot open '") + device.name + "': " + e.what());
  }
}

RtAudioSource::~RtAudioSource() {
  stop();
  try {
    if (audio_ && audio_->isStreamOpen()) audio_->closeStream();
  } catch (const RtAudioError&) {
    // Closing a stream whose server vanished: nothing left to release on our side.
  }
}

void RtAudioSource::start(BlockCallback on_block) {
  if (running_) throw DeviceError("RtAudio: " + description_ + " is already running");
  core_.set_callback(std::move(on_block));
  try {
    audio_->startStream();
  } catch (const RtAudioError& e) {
    throw DeviceError("RtAudio: cannot start " + description_ + ": " + e.what());
  }
  running_ = true;
}

void RtAudioSource::stop() noexcept {
  if (!running_) return;
  try {
    // stopStream returns after the callback thread stopped calling us (RtAudio contract).
    if (audio_->isStreamRunning()) audio_->stopStream();
  } catch (const RtAudioError&) {
    // The server went away: the stream is stopped either way.
  }
  running_ = false;
}

}  // namespace jali::audio
