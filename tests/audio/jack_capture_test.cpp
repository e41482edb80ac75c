// Real devices: a real JACK client (libjack, in this test) plays a corpus recording into the
// runtime's capture ports on the JACK server that tools/scripts/test.sh starts (dummy driver,
// 48 kHz, 256-frame periods); PortAudioSource (PortAudio's JACK host API) and RtAudioSource
// (RtAudio's JACK API) capture it into an SpscAudioRing; the captured stream must contain the
// file at one offset found by cross-correlation.
//
// Tolerances, and why: JACK moves float samples untouched and the player feeds the same signal
// to both capture channels, so after the stereo down-mix each sample equals the file's to
// within 1e-6 (float rounding of (x + x) / 2 is exact; the margin only guards against a
// host API that dithers or converts). The offset itself depends on where in a JACK period the
// player started relative to the capture stream's first block, so it is not predicted: it is
// searched for over the whole capture, and the whole file must then match at that one offset
// (any dropped or repeated block would break it). No ring drops; media-time gaps only where
// the driver reported an xrun, in whole periods.
#include <catch2/catch.hpp>
#include <jack/jack.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "support/jack_player.h"
#include "support/jack_server.h"
#include "runtime/audio/devices.h"
#include "support/corpus_utterance.h"
#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/spsc_audio_ring.h"
#include "runtime/rt/stream_clock.h"

using namespace jali;
using namespace jali::audio;
using jali::test::JackPlayer;

namespace {

struct Capture {
  std::vector<float> samples;
  std::uint64_t gap_frames = 0;
  SourceStats source;
  rt::AudioRingStats ring;
  rt::RealtimeCounters realtime;  // after warm-up
};

Capture capture_while_playing(AudioBackend backend, const std::string& client_name, JackPlayer& player) {
  CaptureConfig cfg;
  cfg.device = "system";  // the JACK server's capture device
  cfg.client_name = client_name;
  cfg.block_frames = 256;
  std::unique_ptr<AudioSource> source = open_capture(backend, cfg);
  REQUIRE(source->sample_rate() == 48000);
  REQUIRE(source->source_channels() == 2);  // the dummy driver's two capture ports, down-mixed

  rt::SpscAudioRing ring(rt::ring_config_for(source->sample_rate(), 1.0, 64));
  source->start([&ring](std::span<const float> mono, std::uint64_t first, std::int64_t arrival) {
    ring.try_push(mono, first, arrival);
  });

  Capture cap;
  rt::StreamClock clock(source->sample_rate());
  std::vector<float> buf(512);
  auto drain = [&] {
    for (rt::AudioChunk c = ring.pop(buf); c.frames > 0; c = ring.pop(buf)) {
      clock.observe(c.first_sample, c.frames, c.arrival_ns);
      cap.samples.insert(cap.samples.end(), buf.begin(), buf.begin() + static_cast<long>(c.frames));
    }
  };
  auto run_for = [&](std::chrono::milliseconds d) {
    const auto until = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < until) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  };

  // Warm-up: the first callbacks may touch lazily initialised state; then count from zero.
  // Counted in periods, not wall time: a loaded dummy server runs slower than real time.
  const auto warm_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (source->stats().blocks < 20 && std::chrono::steady_clock::now() < warm_deadline)
    run_for(std::chrono::milliseconds(20));
  REQUIRE(source->stats().blocks >= 20);
  REQUIRE(player.connect_to(client_name) == 2);
  rt::reset_realtime_counters();
  player.play();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!player.done() && std::chrono::steady_clock::now() < deadline) run_for(std::chrono::milliseconds(20));
  // The tail: 40 more periods of stream (not of wall time: a loaded dummy server runs slower
  // than real time), so the file's last period has passed every buffer on the way.
  const std::uint64_t blocks_at_end = source->stats().blocks;
  const auto tail_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (source->stats().blocks < blocks_at_end + 40 && std::chrono::steady_clock::now() < tail_deadline)
    run_for(std::chrono::milliseconds(20));
  cap.realtime = rt::realtime_counters();
  source->stop();
  drain();
  cap.gap_frames = clock.gap_frames();
  cap.source = source->stats();
  cap.ring = ring.stats();
  return cap;
}

// Lag of `needle` inside `hay` with the largest normalised cross-correlation (brute force over
// every lag: the capture is a few seconds, the needle 2048 samples).
std::size_t best_lag(const std::vector<float>& hay, std::span<const float> needle, double& score) {
  double needle_energy = 0;
  for (float x : needle) needle_energy += double(x) * x;
  std::size_t best = 0;
  score = -1;
  for (std::size_t lag = 0; lag + needle.size() <= hay.size(); ++lag) {
    double dot = 0, energy = 0;
    for (std::size_t i = 0; i < needle.size(); ++i) {
      dot += double(hay[lag + i]) * needle[i];
      energy += double(hay[lag + i]) * hay[lag + i];
    }
    const double r = energy > 0 ? dot / std::sqrt(energy * needle_energy) : 0;
    if (r > score) {
      score = r;
      best = lag;
    }
  }
  return best;
}

void check_capture(AudioBackend backend, const std::string& client_name) {
  if (jali::test::skip_without_jack()) return;
  const AudioClip clip = jali::test::corpus_clip("human_alsa_front_left");
  JackPlayer player(clip.samples);
  REQUIRE(player.ok());
  REQUIRE(player.rate() == clip.sample_rate);

  const Capture cap = capture_while_playing(backend, client_name, player);

  // The dummy server runs without real-time priority: on a loaded machine (parallel test runs,
  // sanitizers) it xruns, and JACK itself then skips or repeats whole periods between its
  // clients (seen: differences always start at a multiple of 256). Two checks:
  //  1. always: every captured period that is not silence is an exact period of the file, in
  //     order (the player starts on a period boundary and every callback is one period, so the
  //     captured samples fall on the file's period grid): we corrupted, reordered or invented
  //     nothing — except that each xrun may tear one period (see below);
  //  2. with no xrun: the whole file is there, contiguously, at the offset found by
  //     cross-correlation, and no media-time gap was recorded.
  const std::size_t period = 256;
  std::vector<float> padded = clip.samples;  // the last, partial period is followed by silence
  padded.resize((padded.size() + period - 1) / period * period, 0.0f);
  const std::size_t file_periods = padded.size() / period;
  std::size_t silent_file_periods = 0;  // all-zero periods of the file are skipped like silence
  for (std::size_t p = 0; p < file_periods; ++p)
    silent_file_periods += std::all_of(padded.begin() + static_cast<long>(p * period),
                                       padded.begin() + static_cast<long>((p + 1) * period),
                                       [](float x) { return x == 0.0f; });
  std::size_t next = 0, matched = 0, foreign = 0;
  for (std::size_t at = 0; at + period <= cap.samples.size(); at += period) {
    const std::span<const float> got(cap.samples.data() + at, period);
    if (std::all_of(got.begin(), got.end(), [](float x) { return x == 0.0f; })) continue;
    bool found = false;
    for (std::size_t p = next == 0 ? 0 : next - 1; p < file_periods && !found; ++p)
      if (std::equal(got.begin(), got.end(), padded.begin() + static_cast<long>(p * period))) {
        found = true;
        next = p + 1;
        ++matched;
      }
    foreign += !found;
  }
  INFO(matched << " of " << file_periods << " file periods captured intact, " << foreign
               << " captured periods not in the file; xruns " << cap.source.xruns);
  // A late client's port buffer is read as it stands (JACK2 asynchronous mode), so an xrun may
  // tear the period being written: at most one foreign period per reported xrun, none without.
  CHECK(foreign <= cap.source.xruns);
  CHECK(matched > 0);

  if (cap.source.xruns == 0) {
    // The loudest 2048-sample window of the file (a distinctive needle, not silence).
    std::size_t loud_at = 0;
    double loudest = -1;
    for (std::size_t at = 0; at + 2048 <= clip.samples.size(); at += 512) {
      double e = 0;
      for (std::size_t i = 0; i < 2048; ++i) e += double(clip.samples[at + i]) * clip.samples[at + i];
      if (e > loudest) {
        loudest = e;
        loud_at = at;
      }
    }
    double score = 0;
    REQUIRE(cap.samples.size() > clip.samples.size());
    const std::size_t lag =
        best_lag(cap.samples, std::span<const float>(clip.samples).subspan(loud_at, 2048), score);
    CHECK(score > 0.999);
    REQUIRE(lag >= loud_at);
    const std::size_t offset = lag - loud_at;  // capture index of the file's first sample
    REQUIRE(offset + clip.samples.size() <= cap.samples.size());
    double max_error = 0;
    for (std::size_t i = 0; i < clip.samples.size(); ++i)
      max_error = std::max(max_error, double(std::abs(cap.samples[offset + i] - clip.samples[i])));
    INFO("offset " << offset << " samples, max error " << max_error);
    CHECK(offset % period == 0);
    CHECK(max_error <= 1e-6);
    CHECK(matched + silent_file_periods == file_periods);
    std::size_t nonzero_before = 0;
    for (std::size_t i = 0; i < offset; ++i) nonzero_before += cap.samples[i] != 0.0f;
    CHECK(nonzero_before == 0);  // before the file: silence from the dummy driver and the player
    CHECK(cap.gap_frames == 0);
  } else {
    WARN("the JACK server reported " << cap.source.xruns
                                     << " xruns (machine under load): only the period-by-period check applies");
  }
  CHECK(cap.gap_frames % period == 0);  // gaps are whole driver periods, where reported
  CHECK(cap.ring.dropped_blocks == 0);
  CHECK(cap.source.frames == cap.samples.size());
  // Real-time safety of the capture callback + down-mix + ring push, after warm-up.
  CHECK(cap.realtime.scopes >= 40);  // at least the tail's periods
  CHECK(cap.realtime.allocations == 0);
  CHECK(cap.realtime.frees == 0);
  CHECK(cap.realtime.locks == 0);
}

}  // namespace

TEST_CASE("PortAudio (JACK host API) captures a file played by a JACK client", "[audio][jack][portaudio]") {
  check_capture(AudioBackend::PortAudio, "jali_pa_capture");
}

TEST_CASE("RtAudio (JACK API) captures a file played by a JACK client", "[audio][jack][rtaudio]") {
  check_capture(AudioBackend::RtAudio, "jali_rt_capture");
}
