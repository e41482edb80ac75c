// `jali say "TEXT"`: a talking TTS character. espeak-ng synthesizes each utterance and reports
// its own phoneme and word events (exact timing); the utterance's frames are computed through
// a VoicePipeline with all of its phonemes pushed before its audio and the whole utterance in
// view (full anticipation at any --latency); the audio plays through PortAudio or RtAudio, and each frame is published over
// OSC when the playback clock (device output latency included) reaches it. --stdin speaks each
// line it reads, so an LLM pipeline can pipe text in. docs/tts.md has the details.
//
//   main thread: read line -> synthesize -> frames -> queue audio + emit frames on the playback clock
//   device callback thread: SpscAudioRing -> speaker (audio_playback.h)
//   publisher thread: SPSC frame queue -> UDP/OSC (net/publisher.h)
#include <CLI/CLI.hpp>
#include <sndfile.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "net/destinations.h"
#include "net/publisher.h"
#include "runtime/audio/device_error.h"
#include "runtime/formats/csv_exporter.h"
#include "runtime/formats/output_file.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/audio/audio_playback.h"
#include "runtime/audio/audio_playback_resampler.h"
#include "runtime/speech/espeak_character.h"
#include "runtime/speech/espeak_synth.h"
#include "tools/command.h"

namespace {

std::atomic<bool> g_say_interrupted{false};
void say_on_signal(int) { g_say_interrupted.store(true, std::memory_order_relaxed); }

std::int64_t now_ns() { return jali::net::steady_now_ns(); }

void sleep_until_ns(std::int64_t t) {
  const std::int64_t d = t - now_ns();
  if (d > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(d, 5'000'000)));
}

// 16-bit PCM WAV, written beside the target and renamed over it when complete.
void write_wav(const std::string& path, const std::vector<float>& samples, int rate) {
  const std::string tmp = path + ".tmp-jali-say";
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(tmp.c_str(), SFM_WRITE, &info);
  if (f == nullptr) throw jali::InputError::at(path, 0, std::string("cannot write: ") + sf_strerror(nullptr));
  const sf_count_t n = sf_writef_float(f, samples.data(), static_cast<sf_count_t>(samples.size()));
  sf_close(f);
  std::error_code ec;
  if (n != static_cast<sf_count_t>(samples.size()) || (std::filesystem::rename(tmp, path, ec), ec)) {
    std::filesystem::remove(tmp, ec);
    throw jali::InputError::at(path, 0, "cannot write the audio");
  }
}

// The phonemes as JSON lines of phoneme events (docs/phoneme-events.md, notation "apple"), so
// `jali render --phonemes` can read them back.
std::string phonemes_jsonl(const std::vector<jali::PhonemeEvent>& events,
                           const std::vector<jali::WordInterval>& words) {
  std::string out = "# jali say: espeak-ng phoneme events (notation apple)\n";
  for (const auto& e : events) {
    nlohmann::ordered_json j;
    j["phoneme"] = std::string(jali::is(e.phoneme, jali::kPause) ? "sil" : jali::apple_symbol(e.phoneme));
    j["notation"] = "apple";
    j["start"] = e.start.seconds;
    j["end"] = e.end.seconds;
    if (!jali::is(e.phoneme, jali::kPause)) {
      if (jali::is(e.phoneme, jali::kVowel)) j["stress"] = static_cast<int>(e.stress);
      if (e.word != jali::PhonemeEvent::kNoWord) {
        j["word"] = words.at(e.word).text;
        j["word_index"] = e.word;
        j["destressed"] = e.destressed_word;
      }
    }
    out += j.dump() + "\n";
  }
  return out;
}

int run_say(int argc, char** argv) {
  CLI::App app{"Speak text with espeak-ng and animate the face in step with the sound", "jali say"};
  std::string text, voice = "en-us", wav_path, csv_path, phonemes_path, backend_name = "portaudio", device;
  std::vector<std::string> osc, profile, map;
  bool from_stdin = false, no_play = false, constant_jali = false;
  double latency_ms = 0.0, fps = 60.0;
  int rate_wpm = 175, pitch = 50, device_rate = 0;
  app.add_option("TEXT", text, "what to say (UTF-8)");
  app.add_flag("--stdin", from_stdin, "speak each line read from standard input (after TEXT, if given)");
  app.add_option("--voice", voice, "espeak-ng voice (espeak-ng --voices); the phoneme table is en-us");
  app.add_option("--rate", rate_wpm, "speaking rate, words per minute")->check(CLI::Range(80, 450));
  app.add_option("--pitch", pitch, "espeak-ng pitch 0..100")->check(CLI::Range(0, 100));
  auto* osc_option = app.add_option("--osc", osc, "publish frames to HOST:PORT (repeatable)");
  app.add_option("--profile", profile, "wire profile per --osc: " + jali::net::profile_names())->needs(osc_option);
  app.add_option("--map", map, "retargeting map file per --osc ('-' = the profile's own)")->needs(osc_option);
  app.add_option("--wav", wav_path, "write the synthesized audio (all utterances, 22050 Hz WAV)");
  app.add_option("--csv", csv_path, "write the frames as CSV (t,ja,li,jaw,<visemes>)");
  app.add_option("--phonemes-out", phonemes_path, "write espeak-ng's timed phonemes as JSON lines");
  app.add_flag("--no-play", no_play, "no sound device: frames follow the steady clock (with --osc) or are only written");
  app.add_option("--latency", latency_ms,
                 "send each frame this many ms before its sound plays (time tag = when it plays); "
                 "0 = at the moment it plays. Anticipation is full at any value")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--fps", fps, "frames per second")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--backend", backend_name, "portaudio | rtaudio")->check(CLI::IsMember({"portaudio", "rtaudio"}));
  app.add_option("--device", device, "output device: index or name (`jali devices`); default the first output");
  app.add_option("--device-rate", device_rate, "output sample rate in Hz (default: the device's)")->check(CLI::Range(8000, 192000));
  app.add_flag("--constant-jali", constant_jali, "JA/LI constant (paper Fig. 4) instead of audio-driven");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (text.empty() && !from_stdin) throw jali::InputError("jali say: give TEXT or --stdin");

  jali::net::EncoderConfig common;
  common.fps = static_cast<float>(fps);
  common.latency_ms = static_cast<float>(latency_ms);
  jali::net::PublisherConfig pc;
  pc.destinations = jali::net::destinations_from_options(osc, profile, map, common);
  std::unique_ptr<jali::net::Publisher> publisher;
  if (!pc.destinations.empty()) publisher = std::make_unique<jali::net::Publisher>(pc);

  std::unique_ptr<jali::AudioPlayback> playback;
  if (!no_play) {
    jali::PlaybackConfig cfg;
    cfg.backend = jali::audio::parse_backend(backend_name);
    cfg.device = device;
    cfg.sample_rate = device_rate;
    playback = std::make_unique<jali::AudioPlayback>(cfg);
    playback->start();
    std::fprintf(stderr, "jali say: playing on %s\n", playback->description().c_str());
  }

  jali::SynthOptions so;
  so.voice = voice;
  so.rate_wpm = rate_wpm;
  so.pitch = pitch;
  jali::PipelineConfig pipe;
  pipe.fps = fps;
  pipe.stats = jali::StatsMode::Running;
  pipe.audio_driven_jali = !constant_jali;

  std::signal(SIGINT, say_on_signal);
  std::signal(SIGTERM, say_on_signal);

  std::vector<float> all_audio;
  std::vector<jali::Frame> all_frames;
  std::vector<jali::PhonemeEvent> all_phonemes;
  std::vector<jali::WordInterval> all_words;
  double time_base = 0.0;
  std::uint64_t frame_base = 0, late_frames = 0, dropped_frames = 0, utterances = 0, failed = 0;
  double worst_late_ms = 0.0;
  int sample_rate = 22050;

  auto speak = [&](const std::string& line, const std::string& origin) {
    so.source_name = origin;
    const jali::SynthesizedSpeech s = jali::synthesize(line, so);
    if (s.samples.empty()) return;  // blank line: nothing to say
    sample_rate = s.sample_rate;
    for (const auto& m : s.unmapped)
      std::fprintf(stderr, "jali say: %s: espeak-ng phoneme '%s' has no JALI phoneme (the face rests there)\n",
                   origin.c_str(), m.c_str());
    const jali::UtteranceFrames uf = jali::utterance_frames(s, pipe);
    ++utterances;

    std::vector<float> device_audio;
    std::uint64_t q0 = 0;
    std::size_t queued = 0;
    if (playback) {
      device_audio = jali::resample_clip(s.samples, s.sample_rate, playback->sample_rate());
      q0 = playback->queued();
    }
    const std::int64_t steady_start = now_ns() + 50'000'000;  // --no-play: a little ahead, as a device would be
    for (std::size_t k = 0; k < uf.frames.size() && !g_say_interrupted.load();) {
      if (playback && queued < device_audio.size())
        queued += playback->try_queue(std::span<const float>(device_audio).subspan(queued));
      const double t = uf.frames[k].t.seconds;
      std::optional<std::int64_t> due;  // presentation time: when the frame's sound plays
      if (playback) {
        if (playback->consumed() > q0)
          due = playback->presentation_ns(q0 + static_cast<std::uint64_t>(t * playback->sample_rate() + 0.5));
      } else if (publisher) {
        due = steady_start + static_cast<std::int64_t>(t * 1e9);
      } else {
        due = 0;  // nothing to pace: files only
      }
      const std::int64_t lead = static_cast<std::int64_t>(latency_ms * 1e6);
      if (!due || now_ns() < *due - lead) {
        if (due) sleep_until_ns(*due - lead);
        else std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      jali::Frame f = uf.frames[k];
      f.index += frame_base;
      f.t = jali::MediaTime{time_base + t};
      f.emit_ns = now_ns();
      if (publisher) {
        const double late_ms = static_cast<double>(f.emit_ns - (*due - lead)) / 1e6;
        if (late_ms > 1000.0 / fps) ++late_frames;
        worst_late_ms = std::max(worst_late_ms, late_ms);
        if (!publisher->submit(f, *due)) ++dropped_frames;
      }
      all_frames.push_back(f);
      ++k;
    }
    // Let the utterance finish playing before the next one (its audio is the clock).
    while (playback && !g_say_interrupted.load() && playback->consumed() < q0 + device_audio.size()) {
      if (queued < device_audio.size()) queued += playback->try_queue(std::span<const float>(device_audio).subspan(queued));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const auto word_base = static_cast<std::uint32_t>(all_words.size());
    for (auto w : s.speech.words) {
      w.start = w.start + time_base;
      w.end = w.end + time_base;
      all_words.push_back(std::move(w));
    }
    for (auto e : s.speech.phonemes) {
      e.start = e.start + time_base;
      e.end = e.end + time_base;
      if (e.word != jali::PhonemeEvent::kNoWord) e.word += word_base;
      all_phonemes.push_back(e);
    }
    all_audio.insert(all_audio.end(), s.samples.begin(), s.samples.end());
    time_base += static_cast<double>(s.samples.size()) / s.sample_rate;
    frame_base += uf.frames.size();
  };

  if (!text.empty()) speak(text, "TEXT");
  if (from_stdin) {
    std::string line;
    for (long n = 1; !g_say_interrupted.load() && std::getline(std::cin, line); ++n) {
      try {
        speak(line, "<stdin>:" + std::to_string(n));
      } catch (const jali::InputError& e) {
        // One bad line must not silence the character: say why and go on with the next.
        std::fprintf(stderr, "jali say: error: %s\n", e.what());
        ++failed;
      }
    }
  }
  if (playback) playback->stop();
  if (publisher) publisher->stop();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  if (!wav_path.empty()) write_wav(wav_path, all_audio, sample_rate);
  if (!csv_path.empty()) jali::write_output(csv_path, jali::frames_to_csv(all_frames));
  if (!phonemes_path.empty()) jali::write_output(phonemes_path, phonemes_jsonl(all_phonemes, all_words));

  std::fprintf(stderr, "jali say: %llu utterance(s), %.3f s of speech, %zu phonemes, %zu frames",
               static_cast<unsigned long long>(utterances), time_base, all_phonemes.size(), all_frames.size());
  if (publisher) {
    const auto st = publisher->stats();
    std::fprintf(stderr, ", %llu published, %llu late by more than a frame (worst %.1f ms), %llu dropped",
                 static_cast<unsigned long long>(st.frames_published), static_cast<unsigned long long>(late_frames),
                 worst_late_ms, static_cast<unsigned long long>(dropped_frames + st.frames_dropped));
  }
  if (playback) {
    const auto ps = playback->stats();
    std::fprintf(stderr, ", output latency %.1f ms, %llu idle samples",
                 playback->output_latency() * 1000.0, static_cast<unsigned long long>(ps.idle_samples));
  }
  std::fprintf(stderr, "\n");
  if (g_say_interrupted.load()) return 130;
  return failed > 0 ? 1 : 0;
}

const jali::cli::CommandRegistration kRegistration{
    "say", "speak text with espeak-ng; the face follows the sound (OSC, CSV, WAV)", run_say};

}  // namespace
