#pragma once
// Test helper: a real JACK client (libjack) with one output port that plays a recording once,
// when asked, then silence. Device tests connect it to the capture ports of the runtime's
// audio sources on the JACK dummy server (see jack_server.h) to feed them a known signal.
// Asked to (log_cycles > 0), it logs each cycle it plays in (first sample, frames, JACK time of
// the cycle's start), so a measurement can date every sample it played.
#include <jack/jack.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace jali::test {

class JackPlayer {
 public:
  // When the samples of one cycle went out: [position, position + frames) in the cycle that
  // started at `usecs` (jack_get_cycle_times, JACK's clock: jack_get_time()).
  struct Cycle {
    std::uint64_t position = 0;
    std::uint32_t frames = 0;
    std::uint64_t usecs = 0;
  };

  explicit JackPlayer(std::vector<float> samples, std::size_t log_cycles = 0)
      : samples_(std::move(samples)), cycles_(log_cycles) {
    jack_status_t status{};
    client_ = jack_client_open("jali_test_player", JackNoStartServer, &status);
    if (client_ == nullptr) return;
    port_ = jack_port_register(client_, "out", JACK_DEFAULT_AUDIO_TYPE, JackPortIsOutput, 0);
    jack_set_process_callback(client_, &JackPlayer::process, this);
    ok_ = port_ != nullptr && jack_activate(client_) == 0;
  }
  ~JackPlayer() {
    if (client_ != nullptr) {
      jack_deactivate(client_);
      jack_client_close(client_);
    }
  }
  JackPlayer(const JackPlayer&) = delete;
  JackPlayer& operator=(const JackPlayer&) = delete;

  bool ok() const { return ok_; }
  int rate() const { return static_cast<int>(jack_get_sample_rate(client_)); }

  // Connects our output to every audio input port whose name starts with `client_prefix`.
  int connect_to(const std::string& client_prefix) {
    const char** ports = jack_get_ports(client_, ("^" + client_prefix).c_str(), JACK_DEFAULT_AUDIO_TYPE,
                                        JackPortIsInput);
    int n = 0;
    for (const char** p = ports; p != nullptr && *p != nullptr; ++p)
      if (jack_connect(client_, jack_port_name(port_), *p) == 0) ++n;
    if (ports != nullptr) jack_free(ports);
    return n;
  }
  void play() { playing_.store(true, std::memory_order_release); }
  // Starts playing in the first JACK cycle that sees `counter` >= `at_least` (e.g. a capture
  // callback's sample count: the player runs before the clients it feeds in each cycle, so the
  // file's first sample then lands at that capture index; tests predict the offset with it).
  // `counter` must outlive the playback.
  void play_when(const std::atomic<std::uint64_t>& counter, std::uint64_t at_least) {
    start_at_.store(at_least, std::memory_order_relaxed);
    start_counter_.store(&counter, std::memory_order_release);
  }
  bool done() const { return position_.load(std::memory_order_acquire) >= samples_.size(); }
  // The cycles logged so far (at most log_cycles; read once done()).
  std::vector<Cycle> cycles() const {
    return {cycles_.begin(), cycles_.begin() + static_cast<std::ptrdiff_t>(logged_.load(std::memory_order_acquire))};
  }

 private:
  static int process(jack_nframes_t frames, void* self_ptr) {
    auto* self = static_cast<JackPlayer*>(self_ptr);
    auto* out = static_cast<float*>(jack_port_get_buffer(self->port_, frames));
    std::size_t pos = self->position_.load(std::memory_order_relaxed);
    if (const auto* counter = self->start_counter_.load(std::memory_order_acquire);
        counter != nullptr && counter->load(std::memory_order_acquire) >= self->start_at_.load(std::memory_order_relaxed))
      self->playing_.store(true, std::memory_order_release);
    const bool playing = self->playing_.load(std::memory_order_acquire);
    if (const std::size_t n = self->logged_.load(std::memory_order_relaxed);
        playing && pos < self->samples_.size() && n < self->cycles_.size()) {
      jack_nframes_t current_frames = 0;
      jack_time_t current_usecs = 0, next_usecs = 0;
      float period_usecs = 0;
      jack_get_cycle_times(self->client_, &current_frames, &current_usecs, &next_usecs, &period_usecs);
      self->cycles_[n] = {pos, frames, current_usecs};
      self->logged_.store(n + 1, std::memory_order_release);
    }
    for (jack_nframes_t i = 0; i < frames; ++i)
      out[i] = playing && pos < self->samples_.size() ? self->samples_[pos++] : 0.0f;
    self->position_.store(pos, std::memory_order_release);
    return 0;
  }

  std::vector<float> samples_;
  std::vector<Cycle> cycles_;  // preallocated: the process callback only writes
  std::atomic<std::size_t> logged_{0};
  jack_client_t* client_ = nullptr;
  jack_port_t* port_ = nullptr;
  bool ok_ = false;
  std::atomic<bool> playing_{false};
  std::atomic<std::size_t> position_{0};
  std::atomic<const std::atomic<std::uint64_t>*> start_counter_{nullptr};
  std::atomic<std::uint64_t> start_at_{0};
};

}  // namespace jali::test
