// `jali live`: a capture device (PortAudio or RtAudio) into one engine stream. Phoneme events
// come from the live recognizer (default: pocketsphinx on the same audio, speech::RecognizerFeed),
// or as JSON lines on stdin (docs/phoneme-events.md), or as OSC messages (--phonemes-from osc,
// engine::OscIngest on --listen; docs/protocol.md), or nowhere (--phonemes-from none): one
// engine::LivePhonemes. Frames go to CSV / JSON lines, over UDP/OSC (--osc, e.g. VMC to
// VSeeFace), and to a terminal meter. Runs until Ctrl-C, --seconds, or (with --phonemes-from
// stdin) the end of stdin. Without a usable input device it fails at once with one line naming
// the devices the backend found.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "coarticulation/vocabulary/input_error.h"
#include "runtime/audio/devices.h"
#include "runtime/engine/engine.h"
#include "runtime/live/live_phonemes.h"
#include "runtime/rt/wall_clock.h"
#include "runtime/speech/pocketsphinx_recognizer.h"
#include "runtime/sinks/frame_file_sink.h"
#include "tools/command.h"
#include "tools/cpu_latency_option.h"
#include "tools/run_signals.h"
#include "tools/sink_options.h"

namespace {

struct LiveOptions {
  std::string backend = "portaudio";
  std::string device;
  int rate = 0;  // 0 = the device's
  std::size_t block = 256;
  std::string client_name = "jali";
  int rt_priority = 50;
  int cpu_latency_us = -1;
  std::string phonemes_from = "recognizer";
  std::string listen = "127.0.0.1:39571";
  jali::cli::SinkOptions sinks;
  std::optional<double> latency_ms;  // default: look_ahead_ms()
  double deadline_ms = 2.0;
  double fps = 60.0;
  std::string csv_path, jsonl_path;
  double seconds = 0.0;
  double stats_interval = 0.0;
};

// Fills `o` from the command line; a value when the command ends here (help, a usage error).
std::optional<int> parse_live_options(int argc, char** argv, LiveOptions& o) {
  CLI::App app{"Lip sync from a capture device; phonemes recognized from its audio, or as JSON lines on stdin, "
               "OSC messages, or none",
               "jali live"};
  app.add_option("--backend", o.backend, "portaudio or rtaudio");
  app.add_option("--device", o.device, "input device: index, name or unique part of it (default: the default input)");
  app.add_option("--rate", o.rate, "sample rate in Hz, 16000..48000 (default: the device's)")
      ->check(CLI::Range(16000, 48000));
  app.add_option("--block", o.block, "frames per device callback asked for")->check(CLI::Range(16, 8192));
  app.add_option("--client-name", o.client_name, "JACK client name (JACK backends)");
  app.add_option("--rt-priority", o.rt_priority,
                 "SCHED_FIFO priority of the engine worker (sink one below); 0 = normal scheduling")
      ->check(CLI::Range(0, 99));
  jali::cli::add_cpu_latency_option(app, o.cpu_latency_us);
  app.add_option("--phonemes-from", o.phonemes_from,
                 "where phoneme events come from: recognizer (pocketsphinx on the captured audio), "
                 "stdin (JSON lines), osc (OSC/UDP on --listen), none")
      ->check(CLI::IsMember({"recognizer", "stdin", "osc", "none"}));
  app.add_option("--listen", o.listen, "with --phonemes-from osc: HOST:PORT to receive OSC phoneme events on");
  jali::cli::add_sink_options(app, o.sinks, "show a live JA/LI and viseme meter on stderr");
  app.add_option("--latency", o.latency_ms,
                 "look-ahead L in ms (default: 90 with the recognizer, whose phonemes are shown as soon as "
                 "they are heard; 40 otherwise)")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--deadline", o.deadline_ms, "processing deadline D in ms")->check(CLI::Range(0.001, 10000.0));
  app.add_option("--fps", o.fps, "frames per second")->check(CLI::Range(1.0, 1000.0));
  auto* csv = app.add_option("--csv", o.csv_path, "per-frame CSV output");
  app.add_option("--jsonl", o.jsonl_path, "per-frame JSON lines ('-' = stdout)")->excludes(csv);
  app.add_option("--seconds", o.seconds, "stop after this long (0 = until Ctrl-C or end of stdin)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--stats-interval", o.stats_interval, "print a statistics line every S seconds")
      ->check(CLI::Range(0.0, 86400.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

// The recognizer makes a phoneme final ~130 ms after its end, but its tentative sets show it as
// soon as it is heard: kRecognizedLookAheadMs is the shortest look-ahead at the best accuracy.
double look_ahead_ms(const LiveOptions& o) {
  return o.latency_ms.value_or(o.phonemes_from == "recognizer" ? jali::speech::kRecognizedLookAheadMs : 40.0);
}

// Throws DeviceError naming the devices found (e.g. none: no microphone, no sound server), and
// InputError for a device rate the engine does not take.
std::unique_ptr<jali::audio::AudioSource> open_capture(const LiveOptions& o) {
  jali::audio::CaptureConfig capture;
  capture.device = o.device;
  capture.sample_rate = o.rate;
  capture.block_frames = o.block;
  capture.client_name = o.client_name;
  auto source = jali::audio::open_capture(jali::audio::parse_backend(o.backend), capture);
  const int sample_rate = source->sample_rate();
  if (sample_rate < 16000 || sample_rate > 48000)
    throw jali::InputError(source->description() + ": sample rate " + std::to_string(sample_rate) +
                           " Hz is outside 16000..48000 Hz; ask for one with --rate");
  return source;
}

jali::engine::StreamConfig live_stream_config(const LiveOptions& o, int sample_rate) {
  jali::engine::StreamConfig sc;
  sc.pipeline.sample_rate = sample_rate;
  sc.pipeline.fps = o.fps;
  sc.pipeline.latency = look_ahead_ms(o) / 1000.0;
  sc.deadline_seconds = o.deadline_ms / 1000.0;
  sc.min_block_frames = 16;
  return sc;
}

void print_stream_stats(const jali::engine::Engine& engine, const char* when) {
  const auto s = engine.stats().streams.at(0);
  std::fprintf(stderr, "jali live: %sstream %u: %s\n", when, s.stream, jali::engine::format_stats_line(s).c_str());
}

// Runs until Ctrl-C / SIGTERM (returns true), --seconds or the end of stdin; prints a statistics
// line on SIGUSR1 and every --stats-interval.
bool run_until_stopped(const LiveOptions& o, const jali::engine::Engine& engine,
                       const jali::engine::LivePhonemes& phonemes, jali::cli::RunSignals& signals) {
  const auto t0 = std::chrono::steady_clock::now();
  auto next_stats = t0 + std::chrono::duration<double>(o.stats_interval);
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (signals.interrupted()) return true;
    if (o.seconds > 0.0 && std::chrono::steady_clock::now() - t0 >= std::chrono::duration<double>(o.seconds))
      return false;
    if (phonemes.input_ended()) return false;
    if (signals.take_statistics_request() ||
        (o.stats_interval > 0.0 && std::chrono::steady_clock::now() >= next_stats)) {
      print_stream_stats(engine, "");
      if (o.stats_interval > 0.0) next_stats += std::chrono::duration<double>(o.stats_interval);
    }
  }
}

void print_phoneme_origin_stats(const jali::engine::LivePhonemes& phonemes) {
  if (const auto* feed = phonemes.recognizer()) {
    const auto r = feed->stats();
    std::fprintf(stderr,
                 "jali live: recognizer: %llu events, lag p50 %.0f ms, p99 %.0f ms (event available - phoneme end); "
                 "%.3f s decoded, %llu samples dropped, %llu gap samples, %llu events refused\n",
                 static_cast<unsigned long long>(r.events), r.lag_p50_ms, r.lag_p99_ms, r.audio_seconds,
                 static_cast<unsigned long long>(r.dropped_samples), static_cast<unsigned long long>(r.gap_samples),
                 static_cast<unsigned long long>(r.events_refused));
    if (!r.error.empty()) std::fprintf(stderr, "jali live: error: recognizer: %s\n", r.error.c_str());
  }
  if (const auto* osc = phonemes.osc()) {
    const auto is = osc->stats();
    std::fprintf(stderr,
                 "jali live: osc ingest: %llu packets, %llu phonemes, %llu dropped, %llu malformed, %llu bad "
                 "(address, arguments or values), %llu for an unknown stream\n",
                 static_cast<unsigned long long>(is.packets), static_cast<unsigned long long>(is.phonemes),
                 static_cast<unsigned long long>(is.dropped), static_cast<unsigned long long>(is.malformed + is.oversized),
                 static_cast<unsigned long long>(is.unknown_address + is.bad_arguments + is.bad_values),
                 static_cast<unsigned long long>(is.unknown_stream));
  }
}

void print_exit_stats(const jali::engine::Engine& engine, const jali::audio::AudioSource& source,
                      const jali::engine::LivePhonemes& phonemes) {
  print_stream_stats(engine, "exit: ");
  const auto src = source.stats();
  const std::uint64_t bad_lines = phonemes.lines() ? phonemes.lines()->bad_lines() : 0;
  std::fprintf(stderr, "jali live: device: %llu blocks, %llu samples, %llu xruns, %llu samples lost%s\n",
               static_cast<unsigned long long>(src.blocks), static_cast<unsigned long long>(src.frames),
               static_cast<unsigned long long>(src.xruns), static_cast<unsigned long long>(src.gap_frames),
               bad_lines ? (", " + std::to_string(bad_lines) + " bad phoneme lines").c_str() : "");
  print_phoneme_origin_stats(phonemes);
}

int run_live(int argc, char** argv) {
  LiveOptions o;
  if (const auto exit_code = parse_live_options(argc, argv, o)) return *exit_code;
  const double latency_ms = look_ahead_ms(o);
  const std::unique_ptr<jali::audio::AudioSource> source = open_capture(o);

  // The sinks outlive the engine: its destructor still drains frames into them.
  std::unique_ptr<jali::sinks::FrameSink> sink;
  jali::cli::OscAndMeterSinks osc_and_meter;
  jali::engine::EngineConfig engine_config;
  // Live: the worker must keep up with the device whatever else runs, as audio servers' threads do.
  engine_config.realtime_priority = o.rt_priority;
  jali::engine::Engine engine(engine_config);
  const std::uint32_t id = engine.add_stream(live_stream_config(o, source->sample_rate()));
  sink = jali::sinks::make_frame_file_sink(o.csv_path, o.jsonl_path, {&id, 1});
  engine.add_sink(*sink);
  osc_and_meter.attach(o.sinks, engine, o.fps, latency_ms);
  jali::engine::LivePhonemesConfig pc;
  pc.origin = jali::engine::parse_phoneme_origin(o.phonemes_from);
  pc.sample_rate = source->sample_rate();
  pc.listen = o.listen;
  pc.fd = STDIN_FILENO;
  pc.on_bad_line = [](const std::string& m) { std::fprintf(stderr, "jali live: %s (line ignored)\n", m.c_str()); };
  jali::engine::LivePhonemes phonemes(pc, engine, id);
  std::fprintf(stderr, "jali live: %s, latency %.0f ms, %s\n", source->description().c_str(), latency_ms,
               phonemes.description().c_str());

  jali::cli::RunSignals signals(true);
  const jali::rt::CpuLatencyRequest cpu_latency(o.cpu_latency_us);
  engine.start();
  std::fprintf(stderr, "jali live: threads: %s%s\n", engine.scheduling().c_str(),
               jali::cli::cpu_latency_note(cpu_latency).c_str());
  phonemes.start();
  source->start(phonemes.capture_callback());
  const bool interrupted = run_until_stopped(o, engine, phonemes, signals);
  source->stop();  // no callback runs after this: the audio producer has ended
  phonemes.end_of_input(jali::rt::steady_now_ns());
  engine.wait_finished(std::chrono::seconds(5));
  engine.stop();
  signals.restore();

  print_exit_stats(engine, *source, phonemes);
  osc_and_meter.print_exit_stats("jali live");
  for (const auto& e : engine.sink_errors()) std::fprintf(stderr, "jali live: error: %s\n", e.c_str());
  if (!engine.sink_errors().empty()) return 2;
  // Ctrl-C / SIGTERM: the outputs are complete, but the run was cut short (128 + SIGINT, as
  // shells report it; jali stream does the same).
  return interrupted ? 130 : 0;
}

const jali::cli::CommandRegistration kRegistration{
    "live", "lip sync from a capture device; phonemes recognized from it, from stdin, over OSC, or none", run_live};

}  // namespace
