// `jali live`: a capture device (PortAudio or RtAudio) into one engine stream. Phoneme events
// come from the live recognizer (default: pocketsphinx on the same audio, speech::RecognizerFeed),
// or as JSON lines on stdin (docs/phoneme-events.md), or as OSC messages (--phonemes-from osc,
// engine::OscIngest on --listen; docs/protocol.md), or nowhere (--phonemes-from none). Frames
// go to CSV / JSON lines, over UDP/OSC (--osc, e.g. VMC to VSeeFace), and to a terminal meter.
// Runs until Ctrl-C, --seconds, or (with --phonemes-from stdin) the end of stdin. Without a
// usable input device it fails at once with one line naming the devices the backend found.
//
// The device callback fans each block out to the engine stream and to the recognizer's ring
// (both real-time safe pushes); the recognizer decodes on its own thread.
#include <CLI/CLI.hpp>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "runtime/audio/devices.h"
#include "runtime/engine/engine.h"
#include "runtime/live/osc_ingest.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/rt/wall_clock.h"
#include "runtime/sinks/csv_sink.h"
#include "runtime/sinks/jsonl_sink.h"
#include "runtime/sinks/memory_sink.h"
#include "runtime/formats/phoneme_events_jsonl.h"
#include "runtime/live/recognizer_feed.h"
#include "tools/command.h"
#include "tools/cpu_latency_option.h"
#include "tools/sink_options.h"

namespace {

std::atomic<bool> g_stats_requested{false};
std::atomic<bool> g_interrupted{false};
void on_sigusr1(int) { g_stats_requested.store(true, std::memory_order_relaxed); }
void on_sigint(int) { g_interrupted.store(true, std::memory_order_relaxed); }

// Reads JSON lines from a file descriptor on its own thread and pushes their events into the
// stream (released on arrival). poll() with a short timeout lets stop() end it promptly, so the
// thread is always joined, never detached. Bad lines are reported once each on stderr and
// counted; they never stop the stream.
class LineIngest {
 public:
  LineIngest(int fd, jali::engine::StreamInput& input) : fd_(fd), input_(input) {}
  ~LineIngest() { stop(); }
  void start() { thread_ = std::thread([this] { run(); }); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  bool eof() const { return eof_.load(); }
  std::uint64_t bad_lines() const { return bad_.load(); }

 private:
  void handle(const std::string& line) {
    ++line_no_;
    jali::PhonemeEventLine parsed;
    const std::string error = jali::parse_phoneme_event_line(line, parsed);
    if (!error.empty()) {
      bad_.fetch_add(1);
      std::fprintf(stderr, "jali live: stdin:%llu: %s (line ignored)\n",
                   static_cast<unsigned long long>(line_no_), error.c_str());
      return;
    }
    if (!parsed.is_event) return;
    // Words: the producer's word_index if given, else a new word whenever its text changes.
    std::uint32_t word = jali::PhonemeEvent::kNoWord;
    if (!parsed.word.empty() || parsed.word_index) {
      if (parsed.word_index) {
        word = static_cast<std::uint32_t>(*parsed.word_index);
      } else {
        if (parsed.word != last_word_text_) ++auto_word_;
        word = auto_word_;
      }
      last_word_text_ = parsed.word;
    }
    for (int i = 0; i < parsed.count; ++i) {
      jali::PhonemeEvent e = parsed.events[static_cast<std::size_t>(i)];
      const bool pause = e.phoneme == jali::Phoneme::Silence || e.phoneme == jali::Phoneme::Breath;
      if (!pause) {
        e.word = word;
        e.word_first = parsed.word_first.value_or(false) && i == 0;
        e.word_last = parsed.word_last.value_or(false) && i == parsed.count - 1;
      }
      input_.push_phoneme(e, 0);  // a full queue drops and counts (engine statistics)
    }
  }

  void run() {
    std::string pending;
    char buf[4096];
    while (!stop_.load()) {
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, 100);
      if (r <= 0) continue;
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) break;  // end of input (or an error: same for us)
      pending.append(buf, static_cast<std::size_t>(n));
      std::size_t start = 0;
      for (std::size_t nl; (nl = pending.find('\n', start)) != std::string::npos; start = nl + 1)
        handle(pending.substr(start, nl - start));
      pending.erase(0, start);
    }
    if (!pending.empty() && !stop_.load()) handle(pending);
    eof_.store(true);
  }

  int fd_;
  jali::engine::StreamInput& input_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> eof_{false};
  std::atomic<std::uint64_t> bad_{0};
  std::uint64_t line_no_ = 0;
  std::string last_word_text_;
  std::uint32_t auto_word_ = 0;
};

int run_live(int argc, char** argv) {
  CLI::App app{"Lip sync from a capture device; phonemes recognized from its audio, or as JSON lines on stdin, "
               "OSC messages, or none",
               "jali live"};
  std::string backend_name = "portaudio", device, phonemes_from = "recognizer", csv_path, jsonl_path,
              client_name = "jali", listen = "127.0.0.1:39571";
  std::optional<double> latency_option;
  double deadline_ms = 2.0, fps = 60.0, seconds = 0.0, stats_interval = 0.0;
  int rate = 0;
  std::size_t block = 256;
  app.add_option("--backend", backend_name, "portaudio or rtaudio");
  app.add_option("--device", device, "input device: index, name or unique part of it (default: the default input)");
  app.add_option("--rate", rate, "sample rate in Hz, 16000..48000 (default: the device's)")
      ->check(CLI::Range(16000, 48000));
  app.add_option("--block", block, "frames per device callback asked for")->check(CLI::Range(16, 8192));
  app.add_option("--client-name", client_name, "JACK client name (JACK backends)");
  int rt_priority = 50;
  app.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority of the engine worker (sink one below); 0 = normal scheduling")
      ->check(CLI::Range(0, 99));
  int cpu_latency_us = -1;
  jali::cli::add_cpu_latency_option(app, cpu_latency_us);
  app.add_option("--phonemes-from", phonemes_from,
                 "where phoneme events come from: recognizer (pocketsphinx on the captured audio), "
                 "stdin (JSON lines), osc (OSC/UDP on --listen), none")
      ->check(CLI::IsMember({"recognizer", "stdin", "osc", "none"}));
  app.add_option("--listen", listen, "with --phonemes-from osc: HOST:PORT to receive OSC phoneme events on");
  jali::cli::SinkOptions sink_options;
  jali::cli::add_sink_options(app, sink_options, "show a live JA/LI and viseme meter on stderr");
  app.add_option("--latency", latency_option,
                 "look-ahead L in ms (default: 275 with the recognizer, whose events come ~130 ms after each "
                 "phoneme's end; 40 otherwise)")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--deadline", deadline_ms, "processing deadline D in ms")->check(CLI::Range(0.001, 10000.0));
  app.add_option("--fps", fps, "frames per second")->check(CLI::Range(1.0, 1000.0));
  auto* csv = app.add_option("--csv", csv_path, "per-frame CSV output");
  app.add_option("--jsonl", jsonl_path, "per-frame JSON lines ('-' = stdout)")->excludes(csv);
  app.add_option("--seconds", seconds, "stop after this long (0 = until Ctrl-C or end of stdin)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--stats-interval", stats_interval, "print a statistics line every S seconds")
      ->check(CLI::Range(0.0, 86400.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  // The recognizer makes a phoneme known ~130 ms (p50, p99 ~240 ms) after its end: with a short
  // look-ahead most frames are out before their phoneme arrives and stay neutral or provisional.
  // 275 ms is the shortest with the best frame agreement on the dev corpus (docs/recognition.md,
  // `tools_tests "[.sweep]"`, with the streaming preview: 16 % at 40 ms, 38 % at 200 ms, 46.9 % at
  // 275 ms, 45.6 % from 500 ms on).
  const double latency_ms = latency_option.value_or(phonemes_from == "recognizer" ? 275.0 : 40.0);
  const jali::audio::AudioBackend backend = jali::audio::parse_backend(backend_name);
  jali::audio::CaptureConfig capture;
  capture.device = device;
  capture.sample_rate = rate;
  capture.block_frames = block;
  capture.client_name = client_name;
  // Throws DeviceError naming the devices found (e.g. none: no microphone, no sound server).
  std::unique_ptr<jali::audio::AudioSource> source = jali::audio::open_capture(backend, capture);
  const int sample_rate = source->sample_rate();
  if (sample_rate < 16000 || sample_rate > 48000)
    throw jali::InputError(source->description() + ": sample rate " + std::to_string(sample_rate) +
                           " Hz is outside 16000..48000 Hz; ask for one with --rate");

  // The sinks outlive the engine: its destructor still drains frames into them.
  std::unique_ptr<jali::sinks::FrameSink> sink;
  jali::cli::OscAndMeterSinks osc_and_meter;
  jali::engine::EngineConfig engine_config;
  // Live: the worker must keep up with the device whatever else runs, as audio servers' threads do.
  engine_config.realtime_priority = rt_priority;
  jali::engine::Engine engine(engine_config);
  jali::engine::StreamConfig sc;
  sc.pipeline.sample_rate = sample_rate;
  sc.pipeline.fps = fps;
  sc.pipeline.latency = latency_ms / 1000.0;
  sc.deadline_seconds = deadline_ms / 1000.0;
  sc.min_block_frames = 16;
  const auto id = engine.add_stream(sc);
  if (!csv_path.empty())
    sink = std::make_unique<jali::sinks::CsvSink>(std::map<std::uint32_t, std::string>{{id, csv_path}});
  else if (!jsonl_path.empty())
    sink = std::make_unique<jali::sinks::JsonLinesSink>(jsonl_path);
  else
    sink = std::make_unique<jali::sinks::MemorySink>(false);
  engine.add_sink(*sink);
  osc_and_meter.attach(sink_options, engine, fps, latency_ms);
  // The recognizer loads its model (about 0.2 s) before any audio flows.
  std::unique_ptr<jali::speech::RecognizerFeed> feed;
  if (phonemes_from == "recognizer") {
    jali::speech::RecognizerFeedConfig fc;
    fc.recognizer.sample_rate = sample_rate;
    feed = std::make_unique<jali::speech::RecognizerFeed>(fc, engine.input(id));
  }

  // OSC ingest binds now, so a taken port fails before any audio flows.
  std::unique_ptr<jali::engine::OscIngest> osc_ingest;
  if (phonemes_from == "osc") {
    jali::engine::OscIngestConfig ic;
    ic.listen = listen;
    osc_ingest = std::make_unique<jali::engine::OscIngest>(ic, engine);
  }
  const std::string source_text = phonemes_from == "recognizer" ? "phonemes recognized from the audio (pocketsphinx)"
                                  : phonemes_from == "stdin"    ? "phonemes from stdin"
                                  : phonemes_from == "osc"      ? "phonemes from " + osc_ingest->description()
                                                                : "no phoneme input (mouth stays neutral)";
  std::fprintf(stderr, "jali live: %s, latency %.0f ms, %s\n", source->description().c_str(), latency_ms,
               source_text.c_str());
  std::signal(SIGUSR1, on_sigusr1);
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  const jali::rt::CpuLatencyRequest cpu_latency(cpu_latency_us);
  engine.start();
  std::fprintf(stderr, "jali live: threads: %s%s\n", engine.scheduling().c_str(),
               jali::cli::cpu_latency_note(cpu_latency).c_str());
  std::optional<LineIngest> ingest;
  if (phonemes_from == "stdin") {
    ingest.emplace(STDIN_FILENO, engine.input(id));
    ingest->start();
  }
  if (osc_ingest) osc_ingest->start();
  if (feed) {
    feed->start();
    // Fan-out: the same block to the engine and to the recognizer's ring (two real-time safe
    // pushes; the lambda holds two pointers, so std::function stores it without allocating).
    jali::engine::StreamInput* input = &engine.input(id);
    jali::speech::RecognizerFeed* recognizer = feed.get();
    source->start([input, recognizer](std::span<const float> mono, std::uint64_t first, std::int64_t arrival) {
      input->push_audio(mono, first, arrival);
      recognizer->push_audio(mono, first);
    });
  } else {
    source->start(engine.input(id).block_callback());
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto next_stats = t0 + std::chrono::duration<double>(stats_interval);
  bool interrupted = false;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (g_interrupted.load()) {
      interrupted = true;
      break;
    }
    if (seconds > 0.0 && std::chrono::steady_clock::now() - t0 >= std::chrono::duration<double>(seconds)) break;
    if (ingest && ingest->eof()) break;
    if (g_stats_requested.exchange(false) ||
        (stats_interval > 0.0 && std::chrono::steady_clock::now() >= next_stats)) {
      const auto s = engine.stats().streams.at(0);
      std::fprintf(stderr, "jali live: stream %u: %s\n", s.stream, jali::engine::format_stats_line(s).c_str());
      if (stats_interval > 0.0) next_stats += std::chrono::duration<double>(stats_interval);
    }
  }
  source->stop();  // no callback runs after this: the audio producer has ended
  // The recognizer's last events go in before the stream ends (they would be lost after).
  if (feed) feed->finish();
  if (osc_ingest) osc_ingest->stop();
  engine.input(id).end_of_input(jali::rt::steady_now_ns());
  if (ingest) ingest->stop();
  engine.wait_finished(std::chrono::seconds(5));
  engine.stop();
  std::signal(SIGUSR1, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const auto src = source->stats();
  const auto s = engine.stats().streams.at(0);
  std::fprintf(stderr, "jali live: exit: stream %u: %s\n", s.stream, jali::engine::format_stats_line(s).c_str());
  std::fprintf(stderr, "jali live: device: %llu blocks, %llu samples, %llu xruns, %llu samples lost%s\n",
               static_cast<unsigned long long>(src.blocks), static_cast<unsigned long long>(src.frames),
               static_cast<unsigned long long>(src.xruns), static_cast<unsigned long long>(src.gap_frames),
               ingest && ingest->bad_lines() ? (", " + std::to_string(ingest->bad_lines()) + " bad phoneme lines").c_str() : "");
  if (feed) {
    const auto r = feed->stats();
    std::fprintf(stderr,
                 "jali live: recognizer: %llu events, lag p50 %.0f ms, p99 %.0f ms (event available - phoneme end); "
                 "%.3f s decoded, %llu samples dropped, %llu gap samples, %llu events refused\n",
                 static_cast<unsigned long long>(r.events), r.lag_p50_ms, r.lag_p99_ms, r.audio_seconds,
                 static_cast<unsigned long long>(r.dropped_samples), static_cast<unsigned long long>(r.gap_samples),
                 static_cast<unsigned long long>(r.events_refused));
    if (!r.error.empty()) std::fprintf(stderr, "jali live: error: recognizer: %s\n", r.error.c_str());
  }
  if (osc_ingest) {
    const auto is = osc_ingest->stats();
    std::fprintf(stderr,
                 "jali live: osc ingest: %llu packets, %llu phonemes, %llu dropped, %llu malformed, %llu bad "
                 "(address, arguments or values), %llu for an unknown stream\n",
                 static_cast<unsigned long long>(is.packets), static_cast<unsigned long long>(is.phonemes),
                 static_cast<unsigned long long>(is.dropped), static_cast<unsigned long long>(is.malformed + is.oversized),
                 static_cast<unsigned long long>(is.unknown_address + is.bad_arguments + is.bad_values),
                 static_cast<unsigned long long>(is.unknown_stream));
  }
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
