// `jali stream AUDIO [--phonemes FILE] ...`: file replay through the live path. Each AUDIO (with
// its --phonemes file, if given) or --streams N replicas of one becomes an engine stream; a
// replay thread plays the audio block by block (at real time with --realtime, else as fast as
// the engine takes it).
//   --phonemes FILE: each phoneme is released when a streaming aligner would have it (its end
//     time + --aligner-lag).
//   no --phonemes: the live recognizer (speech::PhoneRecognizer) is run over each file first,
//     fed in the replay's own blocks, and each event is released at the media time the
//     recognizer made it available (the end of the block whose decoding emitted it), exactly
//     as `jali live` would have it. The recognition does not depend on thread timing, so the
//     output is the same every run and in both replay modes.
// Frames go to CSV (one file per stream, the format of `jali render --format csv`) or JSON
// lines. Latency, deadline and drop statistics are printed at exit, on SIGUSR1, and every
// --stats-interval seconds; the recognizer's event count and lag at exit.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/formats/audio_file.h"
#include "runtime/engine/engine.h"
#include "runtime/engine/replay_feeder.h"
#include "runtime/formats/output_file.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/sinks/csv_sink.h"
#include "runtime/sinks/jsonl_sink.h"
#include "runtime/sinks/memory_sink.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/speech/pocketsphinx_recognizer.h"
#include "runtime/speech/pocketsphinx_scoring.h"
#include "coarticulation/notation.h"
#include "tools/command.h"
#include "tools/cpu_latency_option.h"
#include "tools/sink_options.h"

namespace {

std::atomic<bool> g_stats_requested{false};
std::atomic<bool> g_interrupted{false};

void on_sigusr1(int) { g_stats_requested.store(true, std::memory_order_relaxed); }
void on_sigint(int) { g_interrupted.store(true, std::memory_order_relaxed); }

void print_stats(const jali::engine::EngineStats& stats, const char* when) {
  for (const auto& s : stats.streams)
    std::fprintf(stderr, "jali stream: %s: stream %u: %s\n", when, s.stream,
                 jali::engine::format_stats_line(s).c_str());
  if (stats.streams.size() > 1)
    std::fprintf(stderr, "jali stream: %s: all %zu streams: %s\n", when, stats.streams.size(),
                 jali::engine::format_stats_line(stats.total()).c_str());
}

struct Input {
  std::string audio_path;
  std::string phoneme_path;  // "" = recognized
  jali::AudioClip clip;
  jali::AlignedSpeech speech;
  // Recognized inputs only: per event, the sample before which it is released (its
  // availability) and its lag (available - end, ms).
  std::vector<std::uint64_t> release;
  std::vector<double> lags_ms;
  double recognize_seconds = 0.0;  // wall time the recognition took
};

// Runs the live recognizer over the clip in `block` samples at a time (as the replay delivers
// them) and keeps every event with its availability: nothing merged or reordered, the events
// the live feed would push.
void recognize(Input& in, std::size_t block) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<jali::speech::TimedPhonemeEvent> timed;
  jali::speech::recognize_clip(in.clip, jali::speech::RecognizerConfig{}, block, &timed);
  in.speech = jali::AlignedSpeech{};
  in.speech.notation = "arpabet";
  in.speech.duration = jali::MediaTime{in.clip.duration_seconds()};
  for (const auto& t : timed) {
    in.speech.phonemes.push_back(t.event);
    in.release.push_back(static_cast<std::uint64_t>(std::llround(t.available.seconds * in.clip.sample_rate)));
    in.lags_ms.push_back(1000.0 * (t.available - t.event.end));
  }
  in.recognize_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The recognized events as JSON lines (docs/phoneme-events.md) plus each event's "available"
// media time; `jali stream --phonemes` and `jali render --phonemes` read the file back. Written
// whole through the staged writer: a failure leaves no half-written file.
void write_recognized(const Input& in, const std::string& path) {
  std::string text;
  char line[192];
  for (std::size_t i = 0; i < in.speech.phonemes.size(); ++i) {
    const jali::PhonemeEvent& e = in.speech.phonemes[i];
    const std::string label = jali::to_arpabet(jali::StressedPhoneme{e.phoneme, e.stress});
    std::snprintf(line, sizeof line, "{\"phoneme\":\"%s\",\"start\":%.6f,\"end\":%.6f,\"available\":%.6f}\n",
                  label.c_str(), e.start.seconds, e.end.seconds,
                  static_cast<double>(in.release[i]) / in.clip.sample_rate);
    text += line;
  }
  jali::write_output(path, text);
}

int run_stream(int argc, char** argv) {
  CLI::App app{"Stream audio + aligned (or recognized) phonemes through the real-time engine (file replay)", "jali stream"};
  std::vector<std::string> audio_paths, phoneme_paths;
  double latency_ms = 0.0, aligner_lag_ms = 0.0, deadline_ms = 2.0, fps = 60.0, stats_interval = 0.0;
  bool realtime = false, constant_jali = false;
  std::string csv_path, jsonl_path, stats_mode = "running";
  int streams = 1, workers = 1;
  std::size_t block = 256;
  std::optional<float> ja, li;
  app.add_option("AUDIO", audio_paths, "speech audio file(s); one stream each")->required();
  app.add_option("--phonemes", phoneme_paths,
                 "aligned phonemes (TextGrid or JSON lines), one per AUDIO (none: recognize them from the audio)");
  std::string phonemes_out;
  app.add_option("--phonemes-out", phonemes_out,
                 "without --phonemes: write the recognized events as JSON lines (several AUDIO: OUT.s<i>.jsonl)");
  app.add_option("--latency", latency_ms, "look-ahead L in ms: frame k is computed once audio up to t_k + L arrived")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--aligner-lag", aligner_lag_ms, "a phoneme is released at its end time + this (ms)")
      ->check(CLI::Range(0.0, 60000.0));
  app.add_option("--deadline", deadline_ms, "processing deadline D in ms (emit - audio arrival)")
      ->check(CLI::Range(0.001, 10000.0));
  app.add_flag("--realtime", realtime, "pace the replay at real time (default: as fast as possible)");
  app.add_option("--fps", fps, "frames per second")->check(CLI::Range(1.0, 1000.0));
  auto* csv = app.add_option("--csv", csv_path, "per-frame CSV (several streams: OUT.s<i>.csv)");
  app.add_option("--jsonl", jsonl_path, "per-frame JSON lines, all streams ('-' = stdout)")->excludes(csv);
  jali::cli::SinkOptions sink_options;
  jali::cli::add_sink_options(app, sink_options, "show a live JA/LI and viseme meter of the first stream on stderr");
  app.add_option("--streams", streams, "replicas of the single AUDIO/--phonemes pair")->check(CLI::Range(1, 4096));
  app.add_option("--workers", workers, "engine worker threads")->check(CLI::Range(1, 256));
  int rt_priority = 0;
  app.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority of the engine workers (sinks one below, --realtime replay one above); 0 = normal")
      ->check(CLI::Range(0, 99));
  int cpu_latency_us = -1;
  jali::cli::add_cpu_latency_option(app, cpu_latency_us);
  app.add_option("--block", block, "samples per replayed audio block")->check(CLI::Range(1, 65536));
  app.add_option("--stats", stats_mode, "JA/LI statistics (streaming uses running)")
      ->check(CLI::IsMember({"running", "global"}));
  app.add_option("--stats-interval", stats_interval, "print a statistics line every S seconds (0 = only at exit)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--ja", ja, "JA override, 0..1")->check(CLI::Range(0.0, 1.0));
  app.add_option("--li", li, "LI override, 0..1")->check(CLI::Range(0.0, 1.0));
  app.add_flag("--constant-jali", constant_jali, "no audio-driven JA/LI: the paper's Fig. 4 values");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const bool recognized = phoneme_paths.empty();
  if (!recognized && audio_paths.size() != phoneme_paths.size())
    throw jali::InputError("give one --phonemes FILE per AUDIO, or none to recognize the phonemes of every AUDIO (" +
                           std::to_string(audio_paths.size()) + " audio, " + std::to_string(phoneme_paths.size()) +
                           " phoneme files; mixing recognized and given phonemes is not supported)");
  if (recognized && aligner_lag_ms > 0.0)
    throw jali::InputError("--aligner-lag simulates an aligner for --phonemes files; recognized phonemes are "
                           "released when the recognizer has them");
  if (!recognized && !phonemes_out.empty())
    throw jali::InputError("--phonemes-out writes recognized phonemes: it needs AUDIO without --phonemes");
  if (streams > 1 && audio_paths.size() != 1)
    throw jali::InputError("--streams N replicates one AUDIO/--phonemes pair; got " +
                           std::to_string(audio_paths.size()));
  if (stats_mode == "global")
    throw jali::InputError("--stats global needs the whole clip before the first frame; a stream "
                           "can only use running statistics (use `jali render --stats global`)");

  // Load everything first: errors are reported before any thread starts or file is created.
  std::vector<std::unique_ptr<Input>> inputs;
  for (std::size_t i = 0; i < audio_paths.size(); ++i) {
    auto in = std::make_unique<Input>();
    in->audio_path = audio_paths[i];
    in->clip = jali::read_audio_file(in->audio_path);
    if (recognized) {
      inputs.push_back(std::move(in));
      continue;
    }
    in->phoneme_path = phoneme_paths[i];
    in->speech = jali::read_phoneme_file(in->phoneme_path);
    const double audio_end = in->clip.duration_seconds();
    if (in->speech.duration.seconds > audio_end + 0.5)
      throw jali::InputError::at(in->phoneme_path, 0,
                                 "phonemes run to " + std::to_string(in->speech.duration.seconds) +
                                     " s but " + in->audio_path + " ends at " + std::to_string(audio_end) +
                                     " s: the files do not belong together");
    inputs.push_back(std::move(in));
  }
  // Recognition before any engine thread starts: a missing model fails here, and the replay
  // then only releases what the recognizer produced. Each file gets its own recognizer.
  if (recognized) {
    for (auto& in : inputs) recognize(*in, block);
    if (!phonemes_out.empty())
      for (std::size_t i = 0; i < inputs.size(); ++i)
        write_recognized(*inputs[i], jali::sinks::per_stream_path(phonemes_out, i, inputs.size()));
  }

  // The sinks outlive the engine: its destructor still drains frames into them.
  std::unique_ptr<jali::sinks::FrameSink> sink;
  jali::cli::OscAndMeterSinks osc_and_meter;
  jali::engine::EngineConfig engine_config;
  engine_config.workers = workers;
  engine_config.realtime_priority = rt_priority;
  jali::engine::Engine engine(engine_config);
  std::vector<jali::engine::ReplayStream> replay;
  const std::size_t count = inputs.size() > 1 ? inputs.size() : static_cast<std::size_t>(streams);
  for (std::size_t i = 0; i < count; ++i) {
    const Input& in = *inputs[inputs.size() > 1 ? i : 0];
    jali::engine::StreamConfig sc;
    sc.pipeline.sample_rate = in.clip.sample_rate;
    sc.pipeline.fps = fps;
    sc.pipeline.latency = latency_ms / 1000.0;
    sc.pipeline.stats = jali::StatsMode::Running;
    sc.pipeline.ja_override = ja;
    sc.pipeline.li_override = li;
    sc.pipeline.audio_driven_jali = !constant_jali;
    sc.deadline_seconds = deadline_ms / 1000.0;
    sc.min_block_frames = std::min<std::size_t>(block, 32);
    const auto id = engine.add_stream(sc);
    replay.push_back({&engine.input(id), in.clip.samples, in.speech.phonemes, aligner_lag_ms / 1000.0, in.release});
  }

  if (!csv_path.empty()) {
    std::map<std::uint32_t, std::string> files;
    for (std::size_t i = 0; i < count; ++i)
      files[static_cast<std::uint32_t>(i)] = jali::sinks::per_stream_path(csv_path, i, count);
    sink = std::make_unique<jali::sinks::CsvSink>(files);
  } else if (!jsonl_path.empty()) {
    sink = std::make_unique<jali::sinks::JsonLinesSink>(jsonl_path);
  } else {
    sink = std::make_unique<jali::sinks::MemorySink>(false);  // statistics only
  }
  engine.add_sink(*sink);
  osc_and_meter.attach(sink_options, engine, fps, latency_ms);

  jali::engine::ReplayConfig rc;
  rc.realtime = realtime;
  rc.block_frames = block;
  rc.realtime_priority = realtime && rt_priority > 0 ? std::min(99, rt_priority + 1) : 0;
  jali::engine::ReplayFeeder feeder(std::move(replay), rc);

  std::signal(SIGUSR1, on_sigusr1);
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  const jali::rt::CpuLatencyRequest cpu_latency(cpu_latency_us);
  engine.start();
  feeder.start();
  if (rt_priority > 0 || cpu_latency_us >= 0)
    std::fprintf(stderr, "jali stream: threads: %s%s%s\n", engine.scheduling().c_str(),
                 realtime ? (", replay " + feeder.scheduling()).c_str() : "",
                 jali::cli::cpu_latency_note(cpu_latency).c_str());
  const auto t0 = std::chrono::steady_clock::now();
  auto next_stats = t0 + std::chrono::duration<double>(stats_interval);
  bool interrupted = false;
  // The control thread sleeps on the engine's "finished" doorbell; it wakes at most every
  // 200 ms to serve SIGUSR1, the periodic line and Ctrl-C.
  while (!engine.wait_finished(std::chrono::milliseconds(200))) {
    if (g_stats_requested.exchange(false)) print_stats(engine.stats(), "now");
    if (stats_interval > 0.0 && std::chrono::steady_clock::now() >= next_stats) {
      print_stats(engine.stats(), "periodic");
      next_stats += std::chrono::duration<double>(stats_interval);
    }
    if (g_interrupted.load()) {
      interrupted = true;
      break;
    }
  }
  feeder.stop();
  engine.stop();
  std::signal(SIGUSR1, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto stats = engine.stats();
  print_stats(stats, "exit");
  double media = 0.0;
  for (std::size_t i = 0; i < count; ++i) media += inputs[inputs.size() > 1 ? i : 0]->clip.duration_seconds();
  std::fprintf(stderr, "jali stream: %zu stream(s) on %d worker(s), %.3f s of audio in %.3f s wall (%.1fx real time)%s\n",
               count, workers, media, wall, wall > 0 ? media / wall : 0.0, interrupted ? ", interrupted" : "");
  if (recognized) {
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const Input& in = *inputs[i];
      std::fprintf(stderr,
                   "jali stream: recognizer: %s: %zu events, lag p50 %.0f ms, p99 %.0f ms (event available - "
                   "phoneme end), recognized in %.3f s\n",
                   in.audio_path.c_str(), in.speech.phonemes.size(), jali::speech::quantile(in.lags_ms, 0.5),
                   jali::speech::quantile(in.lags_ms, 0.99), in.recognize_seconds);
    }
  }
  osc_and_meter.print_exit_stats("jali stream");
  for (const auto& e : engine.sink_errors()) std::fprintf(stderr, "jali stream: error: %s\n", e.c_str());
  if (!engine.sink_errors().empty()) return 2;
  return interrupted ? 130 : 0;
}

const jali::cli::CommandRegistration kRegistration{
    "stream", "replay audio + phonemes through the real-time engine (latency, deadlines, drops)", run_stream};

}  // namespace
