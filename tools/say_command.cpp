// `jali say "TEXT"`: a talking TTS character. espeak-ng synthesizes each utterance and reports
// its own phoneme and word events (exact timing); the utterance's frames are computed through
// a VoicePipeline with all of its phonemes pushed before its audio and the whole utterance in
// view (full anticipation at any --latency); the audio plays through PortAudio or RtAudio, and
// each frame is published over OSC when the playback clock (device output latency included)
// reaches it (UtterancePresenter). --stdin speaks each line it reads, so an LLM pipeline can
// pipe text in. docs/tts.md has the details.
//
//   main thread: read line -> synthesize -> frames -> queue audio + emit frames on the playback clock
//   device callback thread: SpscAudioRing -> speaker (audio_playback.h)
//   publisher thread: SPSC frame queue -> UDP/OSC (runtime/sinks/publisher.h)
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coarticulation/vocabulary/input_error.h"
#include "net/destinations.h"
#include "runtime/sinks/publisher.h"
#include "runtime/audio/audio_playback.h"
#include "runtime/formats/csv_exporter.h"
#include "runtime/formats/output_file.h"
#include "runtime/formats/phoneme_events_jsonl_writer.h"
#include "runtime/formats/wav_writer.h"
#include "runtime/speech/espeak_character.h"
#include "runtime/speech/espeak_synth.h"
#include "tools/command.h"
#include "tools/run_signals.h"
#include "tools/utterance_presenter.h"

namespace {

struct SayOptions {
  std::string text;
  bool from_stdin = false;
  std::string voice = "en-us";
  int rate_wpm = 175, pitch = 50;
  std::vector<std::string> osc, profile, map;
  std::string wav_path, csv_path, phonemes_path;
  bool no_play = false;
  double latency_ms = 0.0, fps = 60.0;
  std::string backend = "portaudio", device;
  int device_rate = 0;
  bool constant_jali = false;
};

// Fills `o` from the command line; a value when the command ends here (help, a usage error).
std::optional<int> parse_say_options(int argc, char** argv, SayOptions& o) {
  CLI::App app{"Speak text with espeak-ng and animate the face in step with the sound", "jali say"};
  app.add_option("TEXT", o.text, "what to say (UTF-8)");
  app.add_flag("--stdin", o.from_stdin, "speak each line read from standard input (after TEXT, if given)");
  app.add_option("--voice", o.voice, "espeak-ng voice (espeak-ng --voices); the phoneme table is en-us");
  app.add_option("--rate", o.rate_wpm, "speaking rate, words per minute")->check(CLI::Range(80, 450));
  app.add_option("--pitch", o.pitch, "espeak-ng pitch 0..100")->check(CLI::Range(0, 100));
  auto* osc_option = app.add_option("--osc", o.osc, "publish frames to HOST:PORT (repeatable)");
  app.add_option("--profile", o.profile, "wire profile per --osc: " + jali::net::profile_names())->needs(osc_option);
  app.add_option("--map", o.map, "retargeting map file per --osc ('-' = the profile's own)")->needs(osc_option);
  app.add_option("--wav", o.wav_path, "write the synthesized audio (all utterances, 22050 Hz WAV)");
  app.add_option("--csv", o.csv_path, "write the frames as CSV (t,ja,li,jaw,<visemes>)");
  app.add_option("--phonemes-out", o.phonemes_path, "write espeak-ng's timed phonemes as JSON lines");
  app.add_flag("--no-play", o.no_play, "no sound device: frames follow the steady clock (with --osc) or are only written");
  app.add_option("--latency", o.latency_ms,
                 "send each frame this many ms before its sound plays (time tag = when it plays); "
                 "0 = at the moment it plays. Anticipation is full at any value")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--fps", o.fps, "frames per second")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--backend", o.backend, "portaudio | rtaudio")->check(CLI::IsMember({"portaudio", "rtaudio"}));
  app.add_option("--device", o.device, "output device: index or name (`jali devices`); default the first output");
  app.add_option("--device-rate", o.device_rate, "output sample rate in Hz (default: the device's)")->check(CLI::Range(8000, 192000));
  app.add_flag("--constant-jali", o.constant_jali, "JA/LI constant (paper Fig. 4) instead of audio-driven");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

// None without --osc.
std::unique_ptr<jali::sinks::Publisher> open_publisher(const SayOptions& o) {
  jali::net::EncoderConfig common;
  common.fps = static_cast<float>(o.fps);
  common.latency_ms = static_cast<float>(o.latency_ms);
  jali::sinks::PublisherConfig pc;
  pc.destinations = jali::net::destinations_from_options(o.osc, o.profile, o.map, common);
  if (pc.destinations.empty()) return nullptr;
  return std::make_unique<jali::sinks::Publisher>(pc);
}

// None with --no-play; otherwise started. Throws DeviceError.
std::unique_ptr<jali::AudioPlayback> open_playback(const SayOptions& o) {
  if (o.no_play) return nullptr;
  jali::PlaybackConfig cfg;
  cfg.backend = jali::audio::parse_backend(o.backend);
  cfg.device = o.device;
  cfg.sample_rate = o.device_rate;
  auto playback = std::make_unique<jali::AudioPlayback>(cfg);
  playback->start();
  std::fprintf(stderr, "jali say: playing on %s\n", playback->description().c_str());
  return playback;
}

// Everything said so far, on one time line: what --wav, --csv and --phonemes-out write.
struct Transcript {
  std::vector<float> audio;
  std::vector<jali::Frame> frames;  // as emitted
  jali::AlignedSpeech speech;       // phonemes and words
  double seconds = 0.0;             // where the next utterance starts
  std::uint64_t frame_count = 0;    // the next utterance's first frame index
  int sample_rate = 22050;
  std::uint64_t utterances = 0;

  void append(const jali::SynthesizedSpeech& s, std::size_t utterance_frames) {
    const auto word_base = static_cast<std::uint32_t>(speech.words.size());
    for (auto w : s.speech.words) {
      w.start = w.start + seconds;
      w.end = w.end + seconds;
      speech.words.push_back(std::move(w));
    }
    for (auto e : s.speech.phonemes) {
      e.start = e.start + seconds;
      e.end = e.end + seconds;
      if (e.word != jali::PhonemeEvent::kNoWord) e.word += word_base;
      speech.phonemes.push_back(e);
    }
    audio.insert(audio.end(), s.samples.begin(), s.samples.end());
    seconds += static_cast<double>(s.samples.size()) / s.sample_rate;
    frame_count += utterance_frames;
  }
};

struct Speaker {
  jali::SynthOptions synth;
  jali::PipelineConfig pipeline;
  jali::cli::UtterancePresenter& presenter;
  Transcript& transcript;

  // Synthesizes `line` (named `origin` in messages), plays it and emits its frames.
  void speak(const std::string& line, const std::string& origin) {
    synth.source_name = origin;
    const jali::SynthesizedSpeech s = jali::synthesize(line, synth);
    if (s.samples.empty()) return;  // blank line: nothing to say
    transcript.sample_rate = s.sample_rate;
    for (const auto& m : s.unmapped)
      std::fprintf(stderr, "jali say: %s: espeak-ng phoneme '%s' has no JALI phoneme (the face rests there)\n",
                   origin.c_str(), m.c_str());
    const jali::UtteranceFrames uf = jali::utterance_frames(s, pipeline);
    ++transcript.utterances;
    presenter.present(s.samples, s.sample_rate, uf.frames, transcript.frame_count, transcript.seconds,
                      transcript.frames);
    transcript.append(s, uf.frames.size());
  }

  // Speaks each line of standard input until its end or Ctrl-C; returns the lines that failed.
  std::uint64_t speak_stdin(const jali::cli::RunSignals& signals) {
    std::uint64_t failed = 0;
    std::string line;
    for (long n = 1; !signals.interrupted() && std::getline(std::cin, line); ++n) {
      try {
        speak(line, "<stdin>:" + std::to_string(n));
      } catch (const jali::InputError& e) {
        // One bad line must not silence the character: say why and go on with the next.
        std::fprintf(stderr, "jali say: error: %s\n", e.what());
        ++failed;
      }
    }
    return failed;
  }
};

void write_outputs(const SayOptions& o, const Transcript& t) {
  if (!o.wav_path.empty()) jali::write_wav_file(o.wav_path, t.audio, t.sample_rate);
  if (!o.csv_path.empty()) jali::write_output(o.csv_path, jali::frames_to_csv(t.frames));
  if (!o.phonemes_path.empty())
    jali::write_output(o.phonemes_path,
                       jali::phoneme_events_to_jsonl(t.speech, "jali say: espeak-ng phoneme events (notation apple)"));
}

void print_summary(const Transcript& t, const jali::sinks::Publisher* publisher, const jali::AudioPlayback* playback,
                   const jali::cli::PresentedCounts& counts) {
  std::fprintf(stderr, "jali say: %llu utterance(s), %.3f s of speech, %zu phonemes, %zu frames",
               static_cast<unsigned long long>(t.utterances), t.seconds, t.speech.phonemes.size(), t.frames.size());
  if (publisher) {
    const auto st = publisher->stats();
    std::fprintf(stderr, ", %llu published, %llu late by more than a frame (worst %.1f ms), %llu dropped",
                 static_cast<unsigned long long>(st.frames_published), static_cast<unsigned long long>(counts.late_frames),
                 counts.worst_late_ms, static_cast<unsigned long long>(counts.dropped_frames + st.frames_dropped));
  }
  if (playback) {
    const auto ps = playback->stats();
    std::fprintf(stderr, ", output latency %.1f ms, %llu idle samples",
                 playback->output_latency() * 1000.0, static_cast<unsigned long long>(ps.idle_samples));
  }
  std::fprintf(stderr, "\n");
}

int run_say(int argc, char** argv) {
  SayOptions o;
  if (const auto exit_code = parse_say_options(argc, argv, o)) return *exit_code;
  if (o.text.empty() && !o.from_stdin) throw jali::InputError("jali say: give TEXT or --stdin");
  const std::unique_ptr<jali::sinks::Publisher> publisher = open_publisher(o);
  const std::unique_ptr<jali::AudioPlayback> playback = open_playback(o);

  jali::cli::RunSignals signals(false);
  jali::cli::UtterancePresenter presenter(playback.get(), publisher.get(), o.latency_ms, o.fps,
                                          [&signals] { return signals.interrupted(); });
  Transcript transcript;
  Speaker speaker{{}, {}, presenter, transcript};
  speaker.synth.voice = o.voice;
  speaker.synth.rate_wpm = o.rate_wpm;
  speaker.synth.pitch = o.pitch;
  speaker.pipeline.fps = o.fps;
  speaker.pipeline.stats = jali::StatsMode::Running;
  speaker.pipeline.audio_driven_jali = !o.constant_jali;
  std::uint64_t failed = 0;
  if (!o.text.empty()) speaker.speak(o.text, "TEXT");
  if (o.from_stdin) failed = speaker.speak_stdin(signals);
  if (playback) playback->stop();
  if (publisher) publisher->stop();
  signals.restore();

  write_outputs(o, transcript);
  print_summary(transcript, publisher.get(), playback.get(), presenter.counts());
  if (signals.interrupted()) return 130;
  return failed > 0 ? 1 : 0;
}

const jali::cli::CommandRegistration kRegistration{
    "say", "speak text with espeak-ng; the face follows the sound (OSC, CSV, WAV)", run_say};

}  // namespace
