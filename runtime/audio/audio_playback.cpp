#include "runtime/audio/audio_playback.h"

#include <pa_jack.h>
#include <portaudio.h>
#include <RtAudio.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

#include "runtime/audio/device_error.h"
#include "runtime/audio/library_logs.h"
#include "runtime/rt/spsc_audio_ring.h"
#include "runtime/rt/wall_clock.h"

namespace jali {

using audio::DeviceError;
using audio::DeviceInfo;

namespace {

std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

constexpr std::size_t kQueueBlock = 1024;

}  // namespace

DeviceInfo find_output_device(const std::vector<DeviceInfo>& devices, const std::string& selector) {
  std::vector<const DeviceInfo*> outputs;
  for (const auto& d : devices)
    if (d.output_channels > 0) outputs.push_back(&d);
  auto fail = [&](const std::string& why) -> DeviceError {
    std::string msg = why;
    if (outputs.empty()) {
      msg += "; there is no output device (is a sound server running? `jali devices` lists them)";
    } else {
      msg += "; output devices:";
      for (const auto* d : outputs) msg += " [" + std::to_string(d->index) + "] " + d->name + " (" + d->host_api + ")";
    }
    return DeviceError(msg);
  };
  if (outputs.empty()) throw fail("no sound output");
  if (selector.empty()) return *outputs.front();
  if (!selector.empty() && std::all_of(selector.begin(), selector.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const int index = std::stoi(selector);
    for (const auto* d : outputs)
      if (d->index == index) return *d;
    throw fail("no output device with index " + selector);
  }
  for (const auto* d : outputs)
    if (d->name == selector || d->host_api + ": " + d->name == selector || d->host_api + "/" + d->name == selector)
      return *d;
  const DeviceInfo* hit = nullptr;
  for (const auto* d : outputs)
    if (lower(d->name).find(lower(selector)) != std::string::npos) {
      if (hit != nullptr) throw fail("output device '" + selector + "' is ambiguous");
      hit = d;
    }
  if (hit == nullptr) throw fail("no output device '" + selector + "'");
  return *hit;
}

// What the device callback touches: all preallocated.
struct AudioPlayback::Core {
  Core(int rate, int channels, std::size_t max_frames, double ring_seconds)
      : ring(rt::ring_config_for(rate, ring_seconds, 64)),
        scratch(std::make_unique<float[]>(max_frames)),
        scratch_frames(max_frames),
        channels(channels),
        rate(rate) {}

  // Audio thread. `out` interleaved, `channels` per frame.
  void render(float* out, std::size_t frames) noexcept {
    const std::int64_t now = rt::steady_now_ns();
    const std::uint64_t n = out_pos.load(std::memory_order_relaxed);
    const std::int64_t estimate =
        now + latency_ns - static_cast<std::int64_t>(static_cast<double>(n) * 1e9 / rate);
    // The origin is the median estimate of the last kWindow callbacks: robust both to late
    // wake-ups and to the bursts a device (or a JACK server catching up after a stall) runs
    // ahead of real time; the minimum, which would suit late wake-ups alone, follows the bursts.
    if (callbacks.load(std::memory_order_relaxed) < kWarmup) {
      render_samples(out, frames, n);
      return;
    }
    window[window_pos++ % kWindow] = estimate;
    const std::size_t used = std::min<std::size_t>(window_pos, kWindow);
    std::array<std::int64_t, kWindow> sorted = window;  // fixed size: no allocation
    std::nth_element(sorted.begin(), sorted.begin() + used / 2, sorted.begin() + used);
    origin_ns.store(sorted[used / 2], std::memory_order_release);
    render_samples(out, frames, n);
  }

  void render_samples(float* out, std::size_t frames, std::uint64_t n) noexcept {
    std::size_t done = 0;
    while (done < frames) {
      const std::size_t want = std::min(frames - done, scratch_frames);
      std::size_t filled = 0;
      while (filled < want) {
        const rt::AudioChunk c = ring.pop(std::span<float>(scratch.get() + filled, want - filled));
        if (c.frames == 0) break;
        offset.store(static_cast<std::int64_t>(n + done + filled) - static_cast<std::int64_t>(c.first_sample),
                     std::memory_order_release);
        consumed.store(c.first_sample + c.frames, std::memory_order_release);
        filled += c.frames;
      }
      std::fill(scratch.get() + filled, scratch.get() + want, 0.0f);
      if (filled < want) idle.fetch_add(want - filled, std::memory_order_relaxed);
      for (std::size_t i = 0; i < want; ++i)
        for (int ch = 0; ch < channels; ++ch) out[(done + i) * channels + ch] = scratch[i];
      done += want;
    }
    out_pos.store(n + frames, std::memory_order_release);
    callbacks.fetch_add(1, std::memory_order_relaxed);
  }

  rt::SpscAudioRing ring;
  std::unique_ptr<float[]> scratch;
  std::size_t scratch_frames;
  int channels;
  int rate;
  std::int64_t latency_ns = 0;  // set before start
  static constexpr std::size_t kWindow = 32;  // callbacks (~0.17 s at 256 frames, 48 kHz)
  // Callbacks whose times are not used: while a device starts it runs callbacks faster than
  // real time to fill its buffers (seen with JACK: estimates up to ~130 ms early).
  static constexpr std::uint64_t kWarmup = 64;
  std::array<std::int64_t, kWindow> window{};
  std::size_t window_pos = 0;
  std::atomic<std::uint64_t> out_pos{0};
  std::atomic<std::int64_t> origin_ns{std::numeric_limits<std::int64_t>::max()};
  std::atomic<std::int64_t> offset{0};
  std::atomic<std::uint64_t> consumed{0};
  std::atomic<std::uint64_t> idle{0};
  std::atomic<std::uint64_t> callbacks{0};
};

namespace {

int pa_callback(const void*, void* output, unsigned long frames, const PaStreamCallbackTimeInfo*,
                PaStreamCallbackFlags, void* user) {
  static_cast<AudioPlayback::Core*>(user)->render(static_cast<float*>(output), frames);
  return paContinue;
}

int rt_callback(void* output, void*, unsigned int frames, double, RtAudioStreamStatus, void* user) {
  static_cast<AudioPlayback::Core*>(user)->render(static_cast<float*>(output), frames);
  return 0;
}

void rt_error(RtAudioError::Type, const std::string&) {}  // reported by the calls' exceptions

std::string pa_error(const std::string& what, PaError err) {
  return "PortAudio: " + what + ": " + Pa_GetErrorText(err);
}

}  // namespace

struct AudioPlayback::Backend {
  audio::AudioBackend kind = audio::AudioBackend::PortAudio;
  bool pa_initialized = false;
  PaStream* pa = nullptr;
  std::unique_ptr<RtAudio> rt;
  bool running = false;

  ~Backend() {
    if (pa != nullptr) Pa_CloseStream(pa);
    if (pa_initialized) Pa_Terminate();
    if (rt && rt->isStreamOpen()) rt->closeStream();
  }
};

AudioPlayback::AudioPlayback(const PlaybackConfig& config) : backend_(std::make_unique<Backend>()) {
  const DeviceInfo device = find_output_device(audio::list_devices(config.backend), config.device);
  backend_->kind = config.backend;
  const int channels = std::min(device.output_channels, 2);
  rate_ = config.sample_rate > 0 ? config.sample_rate : static_cast<int>(device.default_sample_rate);
  if (rate_ < 8000 || rate_ > 192000)
    throw DeviceError("output device '" + device.name + "' reports " + std::to_string(rate_) +
                      " Hz; give a rate between 8000 and 192000");
  const std::size_t max_frames = std::max<std::size_t>(config.block_frames, 4096);
  core_ = std::make_unique<Core>(rate_, channels, max_frames, config.ring_seconds);

  if (config.backend == audio::AudioBackend::PortAudio) {
    audio::quiet_audio_library_logs();
    static char client[64];  // PaJack_SetClientName keeps the pointer until Pa_Initialize
    std::snprintf(client, sizeof client, "%s", config.client_name.c_str());
    PaJack_SetClientName(client);
    if (const PaError err = Pa_Initialize(); err != paNoError) throw DeviceError(pa_error("cannot initialise", err));
    backend_->pa_initialized = true;
    PaDeviceIndex id = paNoDevice;
    for (PaDeviceIndex i = 0; i < Pa_GetDeviceCount(); ++i) {
      const PaDeviceInfo* d = Pa_GetDeviceInfo(i);
      if (d == nullptr || device.name != d->name || device.host_api != Pa_GetHostApiInfo(d->hostApi)->name) continue;
      if (id == paNoDevice || i == device.backend_id) id = i;
    }
    if (id == paNoDevice) throw DeviceError("PortAudio: output device '" + device.name + "' is gone");
    PaStreamParameters out{};
    out.device = id;
    out.channelCount = channels;
    out.sampleFormat = paFloat32;
    out.suggestedLatency = Pa_GetDeviceInfo(id)->defaultLowOutputLatency;
    if (const PaError err = Pa_OpenStream(&backend_->pa, nullptr, &out, rate_, config.block_frames,
                                          paClipOff | paDitherOff, &pa_callback, core_.get());
        err != paNoError)
      throw DeviceError(pa_error("cannot open '" + device.name + "' for output at " + std::to_string(rate_) + " Hz", err));
    const PaStreamInfo* info = Pa_GetStreamInfo(backend_->pa);
    latency_s_ = info != nullptr ? info->outputLatency : 0.0;
    description_ = "portaudio: " + device.name + " (" + device.host_api + ")";
  } else {
    try {
      backend_->rt = std::make_unique<RtAudio>(RtAudio::getCompiledApiByName(device.host_api));
      backend_->rt->showWarnings(false);
      unsigned int id = 0;
      bool found = false;
      for (unsigned int i = 0; i < backend_->rt->getDeviceCount(); ++i) {
        const RtAudio::DeviceInfo d = backend_->rt->getDeviceInfo(i);
        if (d.probed && d.name == device.name && d.outputChannels > 0) {
          id = i;
          found = true;
          if (static_cast<int>(i) == device.backend_id) break;
        }
      }
      if (!found) throw DeviceError("RtAudio: output device '" + device.name + "' is gone");
      RtAudio::StreamParameters out;
      out.deviceId = id;
      out.nChannels = static_cast<unsigned int>(channels);
      RtAudio::StreamOptions options;
      options.streamName = config.client_name;
      unsigned int frames = static_cast<unsigned int>(config.block_frames);
      backend_->rt->openStream(&out, nullptr, RTAUDIO_FLOAT32, static_cast<unsigned int>(rate_), &frames,
                               &rt_callback, core_.get(), &options, &rt_error);
      if (frames > max_frames)
        throw DeviceError("RtAudio: the device asked for " + std::to_string(frames) + "-frame callbacks");
      latency_s_ = static_cast<double>(backend_->rt->getStreamLatency()) / rate_;
    } catch (const RtAudioError& e) {
      throw DeviceError("RtAudio: cannot open '" + device.name + "' for output: " + e.getMessage());
    }
    description_ = "rtaudio: " + device.name + " (" + device.host_api + ")";
  }
  core_->latency_ns = static_cast<std::int64_t>(latency_s_ * 1e9);
  description_ += ", " + std::to_string(channels) + " ch, " + std::to_string(rate_) + " Hz, output latency " +
                  std::to_string(static_cast<int>(latency_s_ * 1000.0 + 0.5)) + " ms";
}

AudioPlayback::~AudioPlayback() { stop(); }

void AudioPlayback::start() {
  if (backend_->running) return;
  if (backend_->pa != nullptr) {
    if (const PaError err = Pa_StartStream(backend_->pa); err != paNoError)
      throw DeviceError(pa_error("cannot start output", err));
  } else {
    try {
      backend_->rt->startStream();
    } catch (const RtAudioError& e) {
      throw DeviceError("RtAudio: cannot start output: " + e.getMessage());
    }
  }
  backend_->running = true;
  // Wait (bounded) until the clock is usable, so the first utterance is not late.
  const std::int64_t until = rt::steady_now_ns() + 2'000'000'000;
  while (core_->callbacks.load(std::memory_order_relaxed) <= Core::kWarmup && rt::steady_now_ns() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

void AudioPlayback::stop() noexcept {
  if (!backend_ || !backend_->running) return;
  if (backend_->pa != nullptr) {
    Pa_StopStream(backend_->pa);  // returns after the last callback (PortAudio contract)
  } else {
    try {
      backend_->rt->stopStream();
    } catch (const RtAudioError&) {
    }
  }
  backend_->running = false;
}

std::size_t AudioPlayback::try_queue(std::span<const float> samples) noexcept {
  std::size_t taken = 0;
  while (taken < samples.size()) {
    const std::size_t n = std::min(kQueueBlock, samples.size() - taken);
    if (!core_->ring.try_push(samples.subspan(taken, n), queued_, rt::steady_now_ns())) {
      ++refused_;
      break;
    }
    queued_ += n;
    taken += n;
  }
  return taken;
}

std::uint64_t AudioPlayback::consumed() const noexcept { return core_->consumed.load(std::memory_order_acquire); }

std::optional<std::int64_t> AudioPlayback::presentation_ns(std::uint64_t q) const noexcept {
  const std::int64_t origin = core_->origin_ns.load(std::memory_order_acquire);
  if (origin == std::numeric_limits<std::int64_t>::max()) return std::nullopt;
  const std::int64_t offset = core_->offset.load(std::memory_order_acquire);
  return origin + static_cast<std::int64_t>(static_cast<double>(static_cast<std::int64_t>(q) + offset) * 1e9 / rate_);
}

AudioPlayback::Stats AudioPlayback::stats() const noexcept {
  Stats s;
  s.callbacks = core_->callbacks.load(std::memory_order_relaxed);
  s.output_samples = core_->out_pos.load(std::memory_order_relaxed);
  s.idle_samples = core_->idle.load(std::memory_order_relaxed);
  s.refused_blocks = refused_;
  return s;
}

}  // namespace jali
