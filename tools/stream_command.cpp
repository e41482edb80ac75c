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
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coarticulation/vocabulary/input_error.h"
#include "runtime/engine/engine.h"
#include "runtime/engine/replay_feeder.h"
#include "runtime/formats/audio_file.h"
#include "runtime/formats/output_file.h"
#include "runtime/formats/phoneme_events_jsonl_writer.h"
#include "runtime/formats/phoneme_file.h"
#include "runtime/sinks/csv_sink.h"
#include "runtime/sinks/frame_file_sink.h"
#include "runtime/speech/pocketsphinx_recognizer.h"
#include "runtime/speech/pocketsphinx_scoring.h"
#include "tools/command.h"
#include "tools/cpu_latency_option.h"
#include "tools/run_signals.h"
#include "tools/sink_options.h"

namespace {

struct StreamOptions {
  std::vector<std::string> audio_paths, phoneme_paths;
  std::string phonemes_out;
  std::optional<double> latency_ms;
  double aligner_lag_ms = 0.0, deadline_ms = 2.0, fps = 60.0;
  bool realtime = false;
  std::string csv_path, jsonl_path;
  jali::cli::SinkOptions sinks;
  int streams = 1, workers = 1;
  int rt_priority = 0;
  int cpu_latency_us = -1;
  std::size_t block = 256;
  std::string stats_mode = "running";
  double stats_interval = 0.0;
  std::optional<float> ja, li;
  bool constant_jali = false;

  bool recognized() const { return phoneme_paths.empty(); }
  // Recognized phonemes come ~130 ms after their end, heard (tentative) at once: a short look-ahead.
  double look_ahead_ms() const {
    return latency_ms.value_or(recognized() ? jali::speech::kRecognizedLookAheadMs : 0.0);
  }
};

// Fills `o` from the command line; a value when the command ends here (help, a usage error).
std::optional<int> parse_stream_options(int argc, char** argv, StreamOptions& o) {
  CLI::App app{"Stream audio + aligned (or recognized) phonemes through the real-time engine (file replay)", "jali stream"};
  app.add_option("AUDIO", o.audio_paths, "speech audio file(s); one stream each")->required();
  app.add_option("--phonemes", o.phoneme_paths,
                 "aligned phonemes (TextGrid or JSON lines), one per AUDIO (none: recognize them from the audio)");
  app.add_option("--phonemes-out", o.phonemes_out,
                 "without --phonemes: write the recognized events as JSON lines (several AUDIO: OUT.s<i>.jsonl)");
  app.add_option("--latency", o.latency_ms, "look-ahead L in ms: frame k is computed once audio up to t_k + L arrived "
                 "(default: 90 with recognized phonemes, 0 with --phonemes)")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--aligner-lag", o.aligner_lag_ms, "a phoneme is released at its end time + this (ms)")
      ->check(CLI::Range(0.0, 60000.0));
  app.add_option("--deadline", o.deadline_ms, "processing deadline D in ms (emit - audio arrival)")
      ->check(CLI::Range(0.001, 10000.0));
  app.add_flag("--realtime", o.realtime, "pace the replay at real time (default: as fast as possible)");
  app.add_option("--fps", o.fps, "frames per second")->check(CLI::Range(1.0, 1000.0));
  auto* csv = app.add_option("--csv", o.csv_path, "per-frame CSV (several streams: OUT.s<i>.csv)");
  app.add_option("--jsonl", o.jsonl_path, "per-frame JSON lines, all streams ('-' = stdout)")->excludes(csv);
  jali::cli::add_sink_options(app, o.sinks, "show a live JA/LI and viseme meter of the first stream on stderr");
  app.add_option("--streams", o.streams, "replicas of the single AUDIO/--phonemes pair")->check(CLI::Range(1, 4096));
  app.add_option("--workers", o.workers, "engine worker threads")->check(CLI::Range(1, 256));
  app.add_option("--rt-priority", o.rt_priority,
                 "SCHED_FIFO priority of the engine workers (sinks one below, --realtime replay one above); 0 = normal")
      ->check(CLI::Range(0, 99));
  jali::cli::add_cpu_latency_option(app, o.cpu_latency_us);
  app.add_option("--block", o.block, "samples per replayed audio block")->check(CLI::Range(1, 65536));
  app.add_option("--stats", o.stats_mode, "JA/LI statistics (streaming uses running)")
      ->check(CLI::IsMember({"running", "global"}));
  app.add_option("--stats-interval", o.stats_interval, "print a statistics line every S seconds (0 = only at exit)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--ja", o.ja, "JA override, 0..1")->check(CLI::Range(0.0, 1.0));
  app.add_option("--li", o.li, "LI override, 0..1")->check(CLI::Range(0.0, 1.0));
  app.add_flag("--constant-jali", o.constant_jali, "no audio-driven JA/LI: the paper's Fig. 4 values");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

// The combinations the options alone cannot refuse; throws InputError.
void check_stream_options(const StreamOptions& o) {
  if (!o.recognized() && o.audio_paths.size() != o.phoneme_paths.size())
    throw jali::InputError("give one --phonemes FILE per AUDIO, or none to recognize the phonemes of every AUDIO (" +
                           std::to_string(o.audio_paths.size()) + " audio, " + std::to_string(o.phoneme_paths.size()) +
                           " phoneme files; mixing recognized and given phonemes is not supported)");
  if (o.recognized() && o.aligner_lag_ms > 0.0)
    throw jali::InputError("--aligner-lag simulates an aligner for --phonemes files; recognized phonemes are "
                           "released when the recognizer has them");
  if (!o.recognized() && !o.phonemes_out.empty())
    throw jali::InputError("--phonemes-out writes recognized phonemes: it needs AUDIO without --phonemes");
  if (o.streams > 1 && o.audio_paths.size() != 1)
    throw jali::InputError("--streams N replicates one AUDIO/--phonemes pair; got " +
                           std::to_string(o.audio_paths.size()));
  if (o.stats_mode == "global")
    throw jali::InputError("--stats global needs the whole clip before the first frame; a stream "
                           "can only use running statistics (use `jali render --stats global`)");
}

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
  std::vector<jali::engine::PhonemeKind> kinds;  // final, or a tentative set's
  std::size_t final_events = 0;
  double recognize_seconds = 0.0;  // wall time the recognition took
};

// Runs the live recognizer over the clip in `block` samples at a time (as the replay delivers
// them) and keeps every event with its availability: nothing merged or reordered, the events
// the live feed would push.
void recognize(Input& in, std::size_t block) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<jali::speech::TimedPhonemeEvent> timed;
  jali::speech::RecognizerConfig config;
  config.tentative = true;  // the unstable tail, shown by provisional frames as soon as heard
  jali::speech::recognize_clip(in.clip, config, block, &timed);
  in.speech = jali::AlignedSpeech{};
  in.speech.notation = "arpabet";
  in.speech.duration = jali::MediaTime{in.clip.duration_seconds()};
  for (const auto& t : timed) {
    in.speech.phonemes.push_back(t.event);
    in.release.push_back(static_cast<std::uint64_t>(std::llround(t.available.seconds * in.clip.sample_rate)));
    using jali::engine::PhonemeKind;
    in.kinds.push_back(!t.tentative ? PhonemeKind::Final : t.first ? PhonemeKind::TentativeFirst : PhonemeKind::Tentative);
    if (t.tentative) continue;
    ++in.final_events;
    in.lags_ms.push_back(1000.0 * (t.available - t.event.end));
  }
  in.recognize_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The recognized events as JSON lines (docs/phoneme-events.md) with each event's "available"
// media time (its release sample); `jali stream --phonemes` and `jali render --phonemes` read the
// file back. Written whole through the staged writer: a failure leaves no half-written file.
void write_recognized(const Input& in, const std::string& path) {
  std::vector<double> available;
  std::vector<jali::PhonemeEvent> finals;  // tentative sets are not written
  for (std::size_t i = 0; i < in.speech.phonemes.size(); ++i) {
    if (in.kinds[i] != jali::engine::PhonemeKind::Final) continue;
    finals.push_back(in.speech.phonemes[i]);
    available.push_back(static_cast<double>(in.release[i]) / in.clip.sample_rate);
  }
  jali::write_output(path, jali::recognized_events_to_jsonl(finals, available));
}

std::unique_ptr<Input> load_aligned_input(const std::string& audio_path, const std::string& phoneme_path) {
  auto in = std::make_unique<Input>();
  in->audio_path = audio_path;
  in->clip = jali::read_audio_file(audio_path);
  in->phoneme_path = phoneme_path;
  in->speech = jali::read_phoneme_file(phoneme_path);
  const double audio_end = in->clip.duration_seconds();
  if (in->speech.duration.seconds > audio_end + 0.5)
    throw jali::InputError::at(phoneme_path, 0,
                               "phonemes run to " + std::to_string(in->speech.duration.seconds) + " s but " +
                                   audio_path + " ends at " + std::to_string(audio_end) +
                                   " s: the files do not belong together");
  return in;
}

// Everything is loaded (and recognized) before any thread starts or frame file is created, so
// errors are reported first. Recognition: a missing model fails here, and the replay then only
// releases what the recognizer produced. Each file gets its own recognizer.
std::vector<std::unique_ptr<Input>> load_inputs(const StreamOptions& o) {
  std::vector<std::unique_ptr<Input>> inputs;
  for (std::size_t i = 0; i < o.audio_paths.size(); ++i) {
    if (!o.recognized()) {
      inputs.push_back(load_aligned_input(o.audio_paths[i], o.phoneme_paths[i]));
      continue;
    }
    auto in = std::make_unique<Input>();
    in->audio_path = o.audio_paths[i];
    in->clip = jali::read_audio_file(in->audio_path);
    inputs.push_back(std::move(in));
  }
  if (o.recognized()) {
    for (auto& in : inputs) recognize(*in, o.block);
    if (!o.phonemes_out.empty())
      for (std::size_t i = 0; i < inputs.size(); ++i)
        write_recognized(*inputs[i], jali::sinks::per_stream_path(o.phonemes_out, i, inputs.size()));
  }
  return inputs;
}

// Stream i replays input i, or (--streams N) all replay the single input.
const Input& input_of_stream(const std::vector<std::unique_ptr<Input>>& inputs, std::size_t i) {
  return *inputs[inputs.size() > 1 ? i : 0];
}

jali::engine::StreamConfig replay_stream_config(const StreamOptions& o, int sample_rate) {
  jali::engine::StreamConfig sc;
  sc.pipeline.sample_rate = sample_rate;
  sc.pipeline.fps = o.fps;
  sc.pipeline.latency = o.look_ahead_ms() / 1000.0;
  sc.pipeline.stats = jali::StatsMode::Running;
  sc.pipeline.ja_override = o.ja;
  sc.pipeline.li_override = o.li;
  sc.pipeline.audio_driven_jali = !o.constant_jali;
  sc.deadline_seconds = o.deadline_ms / 1000.0;
  sc.min_block_frames = std::min<std::size_t>(o.block, 32);
  return sc;
}

jali::engine::ReplayConfig replay_config(const StreamOptions& o) {
  jali::engine::ReplayConfig rc;
  rc.realtime = o.realtime;
  rc.block_frames = o.block;
  rc.realtime_priority = o.realtime && o.rt_priority > 0 ? std::min(99, o.rt_priority + 1) : 0;
  return rc;
}

// The control thread sleeps on the engine's "finished" doorbell; it wakes at most every 200 ms
// to serve SIGUSR1, the periodic line and Ctrl-C (then returns true).
bool replay_until_finished(jali::engine::Engine& engine, double stats_interval, jali::cli::RunSignals& signals) {
  auto next_stats = std::chrono::steady_clock::now() + std::chrono::duration<double>(stats_interval);
  while (!engine.wait_finished(std::chrono::milliseconds(200))) {
    if (signals.take_statistics_request()) print_stats(engine.stats(), "now");
    if (stats_interval > 0.0 && std::chrono::steady_clock::now() >= next_stats) {
      print_stats(engine.stats(), "periodic");
      next_stats += std::chrono::duration<double>(stats_interval);
    }
    if (signals.interrupted()) return true;
  }
  return false;
}

void print_recognizer_stats(const std::vector<std::unique_ptr<Input>>& inputs) {
  for (const auto& in : inputs)
    std::fprintf(stderr,
                 "jali stream: recognizer: %s: %zu events, lag p50 %.0f ms, p99 %.0f ms (event available - "
                 "phoneme end), recognized in %.3f s\n",
                 in->audio_path.c_str(), in->final_events, jali::speech::quantile(in->lags_ms, 0.5),
                 jali::speech::quantile(in->lags_ms, 0.99), in->recognize_seconds);
}

int run_stream(int argc, char** argv) {
  StreamOptions o;
  if (const auto exit_code = parse_stream_options(argc, argv, o)) return *exit_code;
  check_stream_options(o);
  const std::vector<std::unique_ptr<Input>> inputs = load_inputs(o);

  // The sinks outlive the engine: its destructor still drains frames into them.
  std::unique_ptr<jali::sinks::FrameSink> sink;
  jali::cli::OscAndMeterSinks osc_and_meter;
  jali::engine::EngineConfig engine_config;
  engine_config.workers = o.workers;
  engine_config.realtime_priority = o.rt_priority;
  jali::engine::Engine engine(engine_config);
  std::vector<jali::engine::ReplayStream> replay;
  std::vector<std::uint32_t> ids;
  const std::size_t count = inputs.size() > 1 ? inputs.size() : static_cast<std::size_t>(o.streams);
  double media_seconds = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const Input& in = input_of_stream(inputs, i);
    ids.push_back(engine.add_stream(replay_stream_config(o, in.clip.sample_rate)));
    replay.push_back({&engine.input(ids.back()), in.clip.samples, in.speech.phonemes, o.aligner_lag_ms / 1000.0,
                      in.release, in.kinds});
    media_seconds += in.clip.duration_seconds();
  }
  sink = jali::sinks::make_frame_file_sink(o.csv_path, o.jsonl_path, ids);
  engine.add_sink(*sink);
  osc_and_meter.attach(o.sinks, engine, o.fps, o.look_ahead_ms());
  jali::engine::ReplayFeeder feeder(std::move(replay), replay_config(o));

  jali::cli::RunSignals signals(true);
  const jali::rt::CpuLatencyRequest cpu_latency(o.cpu_latency_us);
  engine.start();
  feeder.start();
  if (o.rt_priority > 0 || o.cpu_latency_us >= 0)
    std::fprintf(stderr, "jali stream: threads: %s%s%s\n", engine.scheduling().c_str(),
                 o.realtime ? (", replay " + feeder.scheduling()).c_str() : "",
                 jali::cli::cpu_latency_note(cpu_latency).c_str());
  const auto t0 = std::chrono::steady_clock::now();
  const bool interrupted = replay_until_finished(engine, o.stats_interval, signals);
  feeder.stop();
  engine.stop();
  signals.restore();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  print_stats(engine.stats(), "exit");
  std::fprintf(stderr, "jali stream: %zu stream(s) on %d worker(s), %.3f s of audio in %.3f s wall (%.1fx real time)%s\n",
               count, o.workers, media_seconds, wall, wall > 0 ? media_seconds / wall : 0.0,
               interrupted ? ", interrupted" : "");
  if (o.recognized()) print_recognizer_stats(inputs);
  osc_and_meter.print_exit_stats("jali stream");
  for (const auto& e : engine.sink_errors()) std::fprintf(stderr, "jali stream: error: %s\n", e.c_str());
  if (!engine.sink_errors().empty()) return 2;
  return interrupted ? 130 : 0;
}

const jali::cli::CommandRegistration kRegistration{
    "stream", "replay audio + phonemes through the real-time engine (latency, deadlines, drops)", run_stream};

}  // namespace
