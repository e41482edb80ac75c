// How far the mouth trails the voice at a VMC receiver, end to end (docs/runtime.md, "End-to-end
// delay of `jali live`"). Hidden ([.live_delay]); tools/scripts/measure_live_delay.sh runs it.
//
// Real parts: the JACK server, a JACK client (JackPlayer) playing speech into the capture ports
// of a running `jali live --profile vmc --latency L` (phonemes from its recognizer: the audio
// alone), and a UDP receiver (OscReceiver) that dates every datagram on steady_clock as it reads
// it. The player logs every JACK cycle it plays in; a sample's sound instant is where a capture
// period ending at that cycle's start puts it: cycle start - (frames - offset in cycle) / rate
// (JACK's clock, mapped to steady_clock). So the capture period is part of the delay.
//
// The files (wav + TextGrid with the true phone times) are played one after another with
// kGap seconds of silence between them. Events, from the TextGrids:
//  - onset: the first vowel after >= kPause s without a phone; the mouth shows it when
//    max(A, I, U, E, O) >= kOpen;
//  - bilabial: P, B or M right after a vowel; the lips show it when max(A, I, U, E, O) <= kClosed.
// Delay of an event at sound instant T (the phone's start) = arrival of the first frame that
// arrives after T and shows it - T. An event whose state the last frame before T already showed
// is skipped ("shown before"); one with no such frame arriving before its phone's end + L +
// kWindow is missed. Parts: look-ahead L; send path = arrival - time tag - L (the wait for the
// block that completes t + L, engine, send, receive); presented = time tag - T, how far past the
// phone's start the first frame that shows it lies (recognizer, model).
// The time tags follow the stream clock, which dates audio by its arrival and follows a device
// clock that runs slow by 100 ppm at most: the dummy server on a loaded machine falls behind by
// more (each late cycle), so its tags drift early over minutes. Each frame's tag is therefore
// corrected by the drift, estimated as the floor of arrival - tag over the frames within
// kFloorWindow of it, minus the floor in the first seconds of the run (when the clock was right).
//
// Settings from the environment: JALI_LIVE_DELAY_FILES (wav files and/or directories of them,
// whitespace-separated; default tests/data/corpus), JALI_LIVE_DELAY_LATENCIES (ms, default
// "60 90"), JALI_LIVE_DELAY_TSV (write every event to this file).
#include <catch2/catch.hpp>
#include <jack/jack.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "analysis/resampler.h"
#include "runtime/formats/audio_file.h"
#include "runtime/formats/phoneme_file.h"
#include "support/jack_player.h"
#include "runtime/rt/wall_clock.h"
#include "tools/cli_support.h"
#include "tools/osc_receiver.h"

using namespace jali;
namespace fs = std::filesystem;

using jali::test::shell_output;

namespace {

constexpr double kGap = 0.8;      // silence between files (s)
constexpr double kLeadIn = 1.5;   // silence before the first file (s)
constexpr double kPause = 0.3;    // no phone for this long: the next vowel is an onset (s)
constexpr double kWindow = 0.2;   // a frame showing an event is presented before its phone's end + this (s)
constexpr double kFloorWindow = 1.0;  // s either side of a frame for its arrival - tag floor
constexpr double kFloorStart = 3.0;   // s of frames (after the first second) whose floor is the reference
constexpr float kOpen = 0.2f;     // mouth open: max(A, I, U, E, O) at or above
constexpr float kClosed = 0.1f;   // lips closed: max(A, I, U, E, O) at or below

bool is_vowel(Phoneme p) { return p < Phoneme::b; }
bool is_bilabial(Phoneme p) { return p == Phoneme::b || p == Phoneme::m || p == Phoneme::p; }
bool is_pause(Phoneme p) { return p == Phoneme::Silence || p == Phoneme::Breath; }

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Event {
  enum Kind { Onset, Bilabial } kind;
  std::string file;
  std::size_t start = 0, end = 0;  // playlist samples of the phone
};

struct Playlist {
  std::vector<float> samples;
  std::vector<Event> events;
  std::size_t files = 0;
};

std::vector<fs::path> speech_files() {
  const char* env = std::getenv("JALI_LIVE_DELAY_FILES");
  std::istringstream in(env != nullptr && *env != '\0' ? env : test::corpus_dir());
  std::vector<fs::path> files;
  for (std::string item; in >> item;) {
    if (fs::is_directory(item)) {
      std::vector<fs::path> dir;
      for (const auto& e : fs::directory_iterator(item))
        if (e.path().extension() == ".wav" && fs::exists(fs::path(e.path()).replace_extension(".TextGrid")))
          dir.push_back(e.path());
      std::sort(dir.begin(), dir.end());
      files.insert(files.end(), dir.begin(), dir.end());
    } else {
      files.emplace_back(item);
    }
  }
  return files;
}

std::vector<double> latencies() {
  const char* env = std::getenv("JALI_LIVE_DELAY_LATENCIES");
  std::istringstream in(env != nullptr && *env != '\0' ? env : "60 90");
  std::vector<double> out;
  for (double l; in >> l;) out.push_back(l);
  return out;
}

Playlist make_playlist(const std::vector<fs::path>& files, int rate) {
  Playlist pl;
  pl.samples.assign(static_cast<std::size_t>(kLeadIn * rate), 0.0f);
  for (const auto& wav : files) {
    const AudioClip clip = read_audio_file(wav.string());
    const AlignedSpeech speech = read_phoneme_file(fs::path(wav).replace_extension(".TextGrid").string());
    const std::size_t base = pl.samples.size();
    const std::vector<float> audio = resample_clip(clip.samples, clip.sample_rate, rate);
    pl.samples.insert(pl.samples.end(), audio.begin(), audio.end());
    pl.samples.insert(pl.samples.end(), static_cast<std::size_t>(kGap * rate), 0.0f);
    ++pl.files;
    auto at = [&](MediaTime t) { return base + static_cast<std::size_t>(std::lround(t.seconds * rate)); };
    double last_speech_end = -1e9;
    bool after_pause = true;
    const PhonemeEvent* previous = nullptr;
    for (const PhonemeEvent& p : speech.phonemes) {
      if (is_pause(p.phoneme)) {
        previous = nullptr;
        continue;
      }
      if (p.start.seconds - last_speech_end >= kPause) after_pause = true;
      if (after_pause && is_vowel(p.phoneme)) {
        pl.events.push_back({Event::Onset, wav.filename().string(), at(p.start), at(p.end)});
        after_pause = false;
      }
      if (is_bilabial(p.phoneme) && previous != nullptr && is_vowel(previous->phoneme) &&
          p.start.seconds - previous->end.seconds < 0.03)
        pl.events.push_back({Event::Bilabial, wav.filename().string(), at(p.start), at(p.end)});
      last_speech_end = p.end.seconds;
      previous = &p;
    }
  }
  return pl;
}

// The sound instant of each played sample, on steady_clock (ns), from the player's cycle log.
class SoundClock {
 public:
  SoundClock(std::vector<test::JackPlayer::Cycle> cycles, int rate, std::int64_t jack_to_steady_ns)
      : cycles_(std::move(cycles)), rate_(rate), offset_(jack_to_steady_ns) {}
  bool covers(std::size_t sample) const {
    return !cycles_.empty() && sample < cycles_.back().position + cycles_.back().frames;
  }
  std::int64_t at(std::size_t sample) const {
    auto c = std::upper_bound(cycles_.begin(), cycles_.end(), sample,
                              [](std::size_t s, const test::JackPlayer::Cycle& y) { return s < y.position; });
    --c;  // the cycle that played `sample`
    const double before_end = static_cast<double>(c->position + c->frames - sample) / rate_;
    return static_cast<std::int64_t>(c->usecs) * 1000 + offset_ - static_cast<std::int64_t>(before_end * 1e9);
  }
  // How far JACK's timeline (samples played / rate) fell behind the cycles' start times over the run (ms).
  double timeline_lag_ms() const {
    if (cycles_.size() < 2) return 0;
    const double elapsed = static_cast<double>(cycles_.back().usecs - cycles_.front().usecs) * 1e-3;
    return elapsed - static_cast<double>(cycles_.back().position - cycles_.front().position) * 1e3 / rate_;
  }
  // Cycles that did not start one period after the previous one (an xrun or a late wake-up).
  std::size_t irregular_cycles() const {
    std::size_t n = 0;
    for (std::size_t i = 1; i < cycles_.size(); ++i) {
      const double expected = cycles_[i - 1].frames * 1e6 / rate_;
      const double got = static_cast<double>(cycles_[i].usecs - cycles_[i - 1].usecs);
      n += std::fabs(got - expected) > 0.5 * expected;
    }
    return n;
  }

 private:
  std::vector<test::JackPlayer::Cycle> cycles_;
  int rate_;
  std::int64_t offset_;
};

// jack_get_time() -> steady_clock, the smallest of a few back-to-back readings.
std::int64_t jack_to_steady_offset_ns() {
  std::int64_t best = 0, best_span = INT64_MAX;
  for (int i = 0; i < 20; ++i) {
    const std::int64_t a = steady_now_ns();
    const std::int64_t j = static_cast<std::int64_t>(jack_get_time()) * 1000;
    const std::int64_t b = steady_now_ns();
    if (b - a < best_span) {
      best_span = b - a;
      best = (a + b) / 2 - j;
    }
  }
  return best;
}

struct VmcFrame {
  std::int64_t arrival_steady_ns = 0;
  std::int64_t tag_steady_ns = 0;  // its time tag, mapped to steady_clock
  float mouth = 0;                 // max(A, I, U, E, O)
};

std::vector<VmcFrame> vmc_frames(const std::vector<test::ReceivedMessage>& messages) {
  std::vector<VmcFrame> frames;
  float mouth = 0;
  for (const auto& m : messages) {
    if (m.address == "/VMC/Ext/Blend/Val" && !m.numbers.empty() && !m.strings.empty()) {
      static const std::vector<std::string> kMouth{"A", "I", "U", "E", "O"};
      if (std::find(kMouth.begin(), kMouth.end(), m.strings[0]) != kMouth.end())
        mouth = std::max(mouth, static_cast<float>(m.numbers[0]));
    } else if (m.address == "/VMC/Ext/Blend/Apply") {
      // The tag is on the system clock; the datagram's arrival on both clocks gives the map.
      const std::int64_t unix_to_steady = m.arrival_steady_ns - m.arrival_unix_ns;
      frames.push_back({m.arrival_steady_ns, m.tag_unix_ns + unix_to_steady, mouth});
      mouth = 0;
    }
  }
  return frames;
}

struct TagDrift {
  double floor_ms = NAN;    // arrival - tag in the first seconds
  double largest_ms = NAN;  // the largest correction made
};

// Takes the stream clock's drift out of the tags (see the top).
TagDrift correct_tag_drift(std::vector<VmcFrame>& frames) {
  if (frames.empty()) return {};
  std::vector<std::int64_t> d(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) d[i] = frames[i].arrival_steady_ns - frames[i].tag_steady_ns;
  const auto window = static_cast<std::int64_t>(kFloorWindow * 1e9);
  std::vector<std::int64_t> floor(frames.size());
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::int64_t t = frames[i].arrival_steady_ns;
    while (frames[lo].arrival_steady_ns < t - window) ++lo;
    while (hi < frames.size() && frames[hi].arrival_steady_ns <= t + window) ++hi;
    floor[i] = *std::min_element(d.begin() + static_cast<std::ptrdiff_t>(lo), d.begin() + static_cast<std::ptrdiff_t>(hi));
  }
  const std::int64_t first = frames.front().arrival_steady_ns;
  std::int64_t reference = INT64_MAX;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::int64_t since = frames[i].arrival_steady_ns - first;
    if (since >= 1'000'000'000 && since < static_cast<std::int64_t>((1.0 + kFloorStart) * 1e9))
      reference = std::min(reference, d[i]);
  }
  if (reference == INT64_MAX) reference = d.front();
  std::int64_t largest = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frames[i].tag_steady_ns += floor[i] - reference;
    // Not from the start-up and the end (frames flushed at the end of input come early).
    const bool inside = frames[i].arrival_steady_ns - first >= 1'000'000'000 &&
                        frames.back().arrival_steady_ns - frames[i].arrival_steady_ns >= 2'000'000'000;
    if (inside && std::llabs(floor[i] - reference) > std::llabs(largest)) largest = floor[i] - reference;
  }
  return {reference * 1e-6, largest * 1e-6};
}

struct Measured {
  const Event* event = nullptr;
  double total_ms = 0, presented_ms = 0, transport_ms = 0;
};

struct Outcome {
  std::vector<Measured> shown;
  std::size_t before = 0, missed = 0, unplayed = 0;
};

Outcome measure(const std::vector<Event>& events, const std::vector<VmcFrame>& frames, const SoundClock& sound,
                double latency_ms) {
  Outcome out;
  for (const Event& e : events) {
    if (!sound.covers(e.end)) {
      ++out.unplayed;
      continue;
    }
    const auto shows = [&](const VmcFrame& f) {
      return e.kind == Event::Onset ? f.mouth >= kOpen : f.mouth <= kClosed;
    };
    const std::int64_t t = sound.at(e.start);
    const std::int64_t last_arrival = sound.at(e.end) + static_cast<std::int64_t>((kWindow + latency_ms * 1e-3) * 1e9);
    auto k = std::find_if(frames.begin(), frames.end(), [&](const VmcFrame& f) { return f.arrival_steady_ns >= t; });
    if (k == frames.begin() || k == frames.end() || shows(*(k - 1))) {
      ++out.before;
      continue;
    }
    for (; k != frames.end() && k->arrival_steady_ns <= last_arrival && !shows(*k); ++k) {
    }
    if (k == frames.end() || k->arrival_steady_ns > last_arrival) {
      ++out.missed;
      continue;
    }
    out.shown.push_back({&e, (k->arrival_steady_ns - t) * 1e-6, (k->tag_steady_ns - t) * 1e-6,
                         (k->arrival_steady_ns - k->tag_steady_ns) * 1e-6 - latency_ms});
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double frac = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - frac) + v[i + 1] * frac : v[i];
}

struct Summary {
  std::size_t n = 0;
  double total50 = NAN, total90 = NAN, presented50 = NAN, presented90 = NAN, transport50 = NAN, transport90 = NAN;
};

Summary summarize(const Outcome& o, int kind) {
  std::vector<double> total, presented, transport;
  for (const auto& m : o.shown)
    if (kind < 0 || m.event->kind == kind) {
      total.push_back(m.total_ms);
      presented.push_back(m.presented_ms);
      transport.push_back(m.transport_ms);
    }
  return {total.size(),
          quantile(total, 0.5),
          quantile(total, 0.9),
          quantile(presented, 0.5),
          quantile(presented, 0.9),
          quantile(transport, 0.5),
          quantile(transport, 0.9)};
}

bool has_ports(const std::string& client) {
  std::istringstream in(shell_output("jack_lsp 2>/dev/null"));
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind(client + ":", 0) == 0;
  return n >= 1;
}

}  // namespace

TEST_CASE("jali live: end-to-end delay of the mouth behind the voice at a VMC receiver, through JACK",
          "[.live_delay][live][recognizer][jack][devices_and_ports]") {
  if (std::system("jack_lsp >/dev/null 2>&1") != 0) {
    WARN("SKIPPED: no JACK server running (tools/scripts/measure_live_delay.sh starts one)");
    SUCCEED("skipped: no JACK server");
    return;
  }
  const std::vector<fs::path> files = speech_files();
  REQUIRE_FALSE(files.empty());
  const test::ScratchDir scratch("live-delay");
  const auto& dir = scratch.path();
  std::ofstream tsv;
  if (const char* p = std::getenv("JALI_LIVE_DELAY_TSV"); p != nullptr && *p != '\0') {
    tsv.open(p);
    tsv << "latency_ms\tkind\tfile\ttotal_ms\tpresented_minus_sound_ms\tsend_path_ms\n";
  }

  for (const double latency : latencies()) {
    Playlist pl;
    // The player is built per run (its cycle log starts empty); its rate is the server's.
    {
      test::JackPlayer probe({});
      REQUIRE(probe.ok());
      pl = make_playlist(files, probe.rate());
    }
    test::JackPlayer player(pl.samples, pl.samples.size() / 16 + 4096);
    REQUIRE(player.ok());
    const int rate = player.rate();
    const double seconds = static_cast<double>(pl.samples.size()) / rate;

    test::OscReceiver receiver;
    const std::string client = "jali-delay-live-" + std::to_string(::getpid());
    const auto err = dir / "live.err", rc = dir / "live.rc";
    fs::remove(rc);
    char lat[32];
    std::snprintf(lat, sizeof lat, "%g", latency);
    // It captures for the playlist plus start-up and a tail; the player starts once its ports exist.
    const std::string live = std::string(JALI_BINARY) + " live --device system --client-name " + client +
                             " --seconds " + std::to_string(static_cast<int>(seconds + 4)) + " --latency " + lat +
                             " --osc " + receiver.endpoint() + " --profile vmc";
    REQUIRE(std::system(("( " + live + " 2>'" + err.string() + "'; echo $? > '" + rc.string() + "' ) &").c_str()) == 0);
    for (int i = 0; i < 100 && !has_ports(client); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    INFO(test::read_file(err));
    REQUIRE(has_ports(client));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    REQUIRE(player.connect_to(client + ":") >= 1);
    const std::int64_t jack_offset_start = jack_to_steady_offset_ns();
    player.play();
    for (int i = 0; i < static_cast<int>(seconds * 10) + 200 && !player.done(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    CHECK(player.done());
    for (int i = 0; i < 200 && !fs::exists(rc); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    REQUIRE(fs::exists(rc));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const std::int64_t jack_offset_end = jack_to_steady_offset_ns();
    const std::string log = test::read_file(err);
    CHECK(std::stoi(test::read_file(rc)) == 0);

    const SoundClock sound(player.cycles(), rate, jack_offset_start);
    std::vector<VmcFrame> frames = vmc_frames(receiver.messages());
    const TagDrift drift = correct_tag_drift(frames);
    const Outcome o = measure(pl.events, frames, sound, latency);
    std::smatch m;
    const bool published = std::regex_search(log, m, std::regex(R"(osc: (\d+) frames published)"));
    const long sent = published ? std::stol(m[1]) : -1;
    std::smatch g;
    const std::string gaps =
        std::regex_search(log, g, std::regex(R"((\d+) gap samples)")) ? g[1].str() : std::string("?");

    std::printf("\njali live --latency %g --profile vmc, %zu files (%.1f s played), %zu frames received of %ld sent, "
                "%zu irregular JACK cycles, recognizer gap samples %s, JACK clock - steady_clock drift %.3f ms\n",
                latency, pl.files, seconds, frames.size(), sent, sound.irregular_cycles(), gaps.c_str(),
                (jack_offset_end - jack_offset_start) * 1e-6);
    std::printf("arrival - time tag: floor %.1f ms in the first seconds; tag drift up to %.1f ms (taken out); "
                "JACK's timeline fell %.1f ms behind its cycle times\n",
                drift.floor_ms, drift.largest_ms, sound.timeline_lag_ms());
    std::printf("events: %zu onsets and bilabials; %zu shown, %zu shown before their sound, %zu missed, %zu not played\n",
                pl.events.size(), o.shown.size(), o.before, o.missed, o.unplayed);
    std::printf("%-9s %4s  %-22s %-26s %-26s\n", "", "n", "total p50 / p90 (ms)", "presented - sound p50/p90",
                "send path p50/p90");
    const char* names[] = {"onsets", "bilabials", "all"};
    const int kinds[] = {Event::Onset, Event::Bilabial, -1};
    for (int i = 0; i < 3; ++i) {
      const Summary s = summarize(o, kinds[i]);
      std::printf("%-9s %4zu  %8.1f / %-11.1f %8.1f / %-15.1f %8.1f / %-15.1f\n", names[i], s.n, s.total50, s.total90,
                  s.presented50, s.presented90, s.transport50, s.transport90);
    }
    const Summary all = summarize(o, -1);
    std::printf("beyond the look-ahead: p50 %.1f ms, p90 %.1f ms\n", all.total50 - latency, all.total90 - latency);
    std::fflush(stdout);
    if (tsv.is_open())
      for (const auto& x : o.shown)
        tsv << latency << '\t' << (x.event->kind == Event::Onset ? "onset" : "bilabial") << '\t' << x.event->file
            << '\t' << x.total_ms << '\t' << x.presented_ms << '\t' << x.transport_ms << '\n';

    // Sanity only (a shared machine: no timing pass/fail): the measurement ran and is causal.
    CHECK(sent > 0);
    CHECK(frames.size() > 0);
    REQUIRE(all.n > 0);
    CHECK(all.total50 > 0);
    CHECK(all.total50 < 2000);
  }
}
