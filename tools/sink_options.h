#pragma once
// The frame outputs `jali live` and `jali stream` share besides their CSV / JSON lines file:
// --osc HOST:PORT (repeatable) with a --profile and a --map per destination
// (net/destinations.h), and --meter, a JA/LI and viseme meter on stderr.
// add_sink_options() registers the options; OscAndMeterSinks builds the sinks they ask for,
// adds them to an engine and prints the publisher's counters at exit. Configuration time only.
#include <memory>
#include <string>
#include <vector>

#include "runtime/engine/engine.h"
#include "runtime/sinks/osc_publisher_sink.h"
#include "runtime/sinks/terminal_meter_sink.h"

namespace CLI {
class App;
}

namespace jali::cli {

struct SinkOptions {
  std::vector<std::string> osc;       // --osc HOST:PORT, one per destination
  std::vector<std::string> profiles;  // --profile NAME per destination
  std::vector<std::string> maps;      // --map FILE per destination
  bool meter = false;                 // --meter
};

// Registers --osc, --profile, --map and --meter on `app`; parsing fills `options`, which must
// outlive the parse. `meter_help` is the --meter help text (what the command meters).
void add_sink_options(CLI::App& app, SinkOptions& options, const std::string& meter_help);

// Owns the sinks. Declare it before the Engine it feeds: the engine's destructor still drains
// frames into its sinks, so they must outlive it.
class OscAndMeterSinks {
 public:
  // Builds the sinks `options` asks for (none, the publisher, the meter or both, in that
  // order) and adds them to `engine`, which has not started. `fps` and `latency_ms` (the
  // command's --fps and look-ahead) are what the native profile's /jali/announce states.
  // Throws jali::InputError for a bad --osc / --profile / --map or a socket that cannot be opened.
  void attach(const SinkOptions& options, engine::Engine& engine, double fps, double latency_ms);

  // With --osc: one line "<command>: osc: N frames published, ..." on stderr. After engine.stop().
  void print_exit_stats(const char* command) const;

 private:
  std::unique_ptr<sinks::OscPublisherSink> osc_;
  std::unique_ptr<sinks::TerminalMeterSink> meter_;
};

}  // namespace jali::cli
