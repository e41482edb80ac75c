#include "tools/sink_options.h"

#include <CLI/CLI.hpp>

#include <cstdio>

#include "net/destinations.h"

namespace jali::cli {

void add_sink_options(CLI::App& app, SinkOptions& options, const std::string& meter_help) {
  auto* osc =
      app.add_option("--osc", options.osc, "publish frames over UDP/OSC to HOST:PORT (repeatable; IPv6 as [addr]:port)");
  // A profile or map belongs to a destination: refused at once without one, before any work.
  app.add_option("--profile", options.profiles,
                 "profile per --osc destination: native, vmc, vmc1, arkit, arkit-osc, oculus, oculus-osc")
      ->needs(osc);
  app.add_option("--map", options.maps, "retargeting map file per --osc destination (overrides the profile's)")
      ->needs(osc);
  app.add_flag("--meter", options.meter, meter_help);
}

void OscAndMeterSinks::attach(const SinkOptions& options, engine::Engine& engine, double fps, double latency_ms) {
  net::EncoderConfig common;
  common.fps = static_cast<float>(fps);
  common.latency_ms = static_cast<float>(latency_ms);
  sinks::SenderConfig pc;
  // Also without --osc: a --profile or --map given alone is refused there.
  pc.destinations = net::destinations_from_options(options.osc, options.profiles, options.maps, common);
  if (!pc.destinations.empty()) {
    osc_ = std::make_unique<sinks::OscPublisherSink>(std::move(pc));
    engine.add_sink(*osc_);
  }
  if (options.meter) {
    meter_ = std::make_unique<sinks::TerminalMeterSink>(stderr);
    engine.add_sink(*meter_);
  }
}

void OscAndMeterSinks::print_exit_stats(const char* command) const {
  if (!osc_) return;
  const sinks::PublisherStats ps = osc_->stats();
  std::fprintf(stderr, "%s: osc: %llu frames published, %llu dropped, %llu datagrams sent, %llu not sent\n", command,
               static_cast<unsigned long long>(ps.frames_published), static_cast<unsigned long long>(ps.frames_dropped),
               static_cast<unsigned long long>(ps.datagrams_sent),
               static_cast<unsigned long long>(ps.datagrams_dropped + ps.send_errors));
}

}  // namespace jali::cli
