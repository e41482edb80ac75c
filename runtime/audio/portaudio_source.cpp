#include "runtime/audio/portaudio_source.h"

#include <pa_jack.h>
#include <portaudio.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "runtime/audio/device_error.h"
#include "runtime/audio/library_logs.h"

namespace jali::audio {

namespace {

std::string pa_error(const char* what, PaError err) {
  return std::string("PortAudio: ") + what + ": " + Pa_GetErrorText(err);
}

// PaJack_SetClientName keeps the pointer and reads it at Pa_Initialize: static storage.
void set_jack_client_name(const std::string& name) {
  static std::mutex m;
  static char storage[64];
  std::lock_guard lock(m);
  std::snprintf(storage, sizeof storage, "%s", name.empty() ? "jali" : name.c_str());
  PaJack_SetClientName(storage);
}

int on_audio(const void* input, void*, unsigned long frames, const PaStreamCallbackTimeInfo* time,
             PaStreamCallbackFlags flags, void* user) {
  auto* core = static_cast<CaptureCore*>(user);
  const double t = time != nullptr && time->inputBufferAdcTime > 0.0 ? time->inputBufferAdcTime : -1.0;
  core->deliver(static_cast<const float*>(input), frames, (flags & paInputOverflow) != 0, t);
  return paContinue;
}

}  // namespace

struct PortAudioSource::Session {
  explicit Session(const std::string& client_name) {
    quiet_audio_library_logs();
    set_jack_client_name(client_name);
    if (const PaError err = Pa_Initialize(); err != paNoError)
      throw DeviceError(pa_error("cannot initialise", err));
  }
  ~Session() { Pa_Terminate(); }
};

PortAudioSource::PortAudioSource(const DeviceInfo& device, const CaptureConfig& config)
    : session_(std::make_unique<Session>(config.client_name)) {
  // Re-find the device now (indices can change between initialisations): same host API and
  // name, preferring the same index.
  PaDeviceIndex id = paNoDevice;
  const PaDeviceIndex count = Pa_GetDeviceCount();
  for (PaDeviceIndex i = 0; i < count; ++i) {
    const PaDeviceInfo* d = Pa_GetDeviceInfo(i);
    if (d == nullptr || device.name != d->name) continue;
    if (device.host_api != Pa_GetHostApiInfo(d->hostApi)->name) continue;
    if (id == paNoDevice || i == device.backend_id) id = i;
  }
  if (id == paNoDevice)
    throw DeviceError("PortAudio: input device '" + device.name + "' (" + device.host_api +
                      ") is gone");
  const PaDeviceInfo* d = Pa_GetDeviceInfo(id);

  const int channels = config.channels > 0 ? config.channels : std::min(d->maxInputChannels, 32);
  if (channels < 1 || channels > d->maxInputChannels)
    throw DeviceError("PortAudio: device '" + device.name + "' has " +
                      std::to_string(d->maxInputChannels) + " input channels, asked for " +
                      std::to_string(channels));
  sample_rate_ = config.sample_rate > 0 ? config.sample_rate : static_cast<int>(d->defaultSampleRate);
  if (sample_rate_ < 16000 || sample_rate_ > 48000)
    throw DeviceError("PortAudio: device '" + device.name + "' would capture at " +
                      std::to_string(sample_rate_) + " Hz; the runtime takes 16000..48000 Hz");

  PaStreamParameters in{};
  in.device = id;
  in.channelCount = channels;
  in.sampleFormat = paFloat32;
  in.suggestedLatency = d->defaultLowInputLatency;
  if (const PaError err = Pa_IsFormatSupported(&in, nullptr, sample_rate_); err != paFormatIsSupported)
    throw DeviceError(pa_error(("device '" + device.name + "' refuses " + std::to_string(channels) +
                                " channels at " + std::to_string(sample_rate_) + " Hz").c_str(), err));

  const unsigned long frames = config.block_frames > 0 ? config.block_frames : paFramesPerBufferUnspecified;
  core_.prepare(sample_rate_, channels, std::max<std::size_t>(config.block_frames, 1024));
  PaStream* stream = nullptr;
  if (const PaError err = Pa_OpenStream(&stream, &in, nullptr, sample_rate_, frames,
                                        paClipOff | paDitherOff, &on_audio, &core_);
      err != paNoError)
    throw DeviceError(pa_error(("cannot open '" + device.name + "'").c_str(), err));
  stream_ = stream;
  description_ = "portaudio: " + device.name + " (" + device.host_api + ", " +
                 std::to_string(channels) + " ch, " + std::to_string(sample_rate_) + " Hz)";
}

PortAudioSource::~PortAudioSource() {
  stop();
  if (stream_ != nullptr) Pa_CloseStream(static_cast<PaStream*>(stream_));
}

void PortAudioSource::start(BlockCallback on_block) {
  if (running_) throw DeviceError("PortAudio: " + description_ + " is already running");
  core_.set_callback(std::move(on_block));
  if (const PaError err = Pa_StartStream(static_cast<PaStream*>(stream_)); err != paNoError)
    throw DeviceError(pa_error(("cannot start " + description_).c_str(), err));
  running_ = true;
}

void PortAudioSource::stop() noexcept {
  if (!running_) return;
  // Pa_StopStream returns after the last callback finished (PortAudio contract).
  Pa_StopStream(static_cast<PaStream*>(stream_));
  running_ = false;
}

}  // namespace jali::audio
