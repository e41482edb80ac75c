// `jali dump`: receive a stream of any profile, print its frames, and report rate, jitter,
// loss (from /jali/seq gaps) and time-tag-to-arrival latency.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "net/profile.h"
#include "runtime/sinks/publisher.h"
#include "net/stream_monitor.h"
#include "net/udp_socket.h"
#include "runtime/rt/wall_clock.h"
#include "tools/command.h"

namespace {

void print_frame(const jali::net::MonitoredFrame& f) {
  using Kind = jali::net::MonitoredFrame::Kind;
  std::string line;
  char buf[160];
  if (f.kind == Kind::Native && f.has_frame_message) {
    std::snprintf(buf, sizeof buf, "frame %lld stream %u t=%.6f ja=%.4f li=%.4f jaw=%.4f",
                  static_cast<long long>(f.index), f.stream, f.t, f.ja, f.li, f.jaw);
    line = buf;
  } else {
    line = f.kind == Kind::Vmc ? "frame vmc" : f.kind == Kind::Native ? "frame native" : "frame osc";
  }
  for (const auto& [name, value] : f.values) {
    std::snprintf(buf, sizeof buf, " %s=%.4f", name.c_str(), value);
    line += buf;
  }
  if (f.tag.ntp > 1) {
    std::snprintf(buf, sizeof buf, " latency_ms=%.3f",
                  static_cast<double>(f.arrival_unix_ns - f.tag.to_unix_ns()) * 1e-6);
    line += buf;
  }
  std::printf("%s\n", line.c_str());
}

std::string ms(const std::optional<double>& v) {
  if (!v) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f ms", *v);
  return buf;
}

struct DumpOptions {
  int port = jali::net::kNativeDefaultPort;
  std::string listen = "127.0.0.1";
  long count = 0;
  double seconds = 0.0;
  bool quiet = false, json = false;
  std::size_t max_packet = 65536;
};

// Fills `o` from the command line; a value when the command ends here (help, a usage error).
std::optional<int> parse_dump_options(int argc, char** argv, DumpOptions& o) {
  CLI::App app{"Receive an OSC stream of any profile (native, vmc, arkit, oculus), print its frames "
               "and report rate, jitter, loss and latency"};
  app.add_option("--port", o.port, "UDP port to listen on")->check(CLI::Range(0, 65535));
  app.add_option("--listen", o.listen, "address to bind (loopback unless told otherwise; ::1 for IPv6)");
  app.add_option("--count", o.count, "stop after N frames (0 = no limit)")->check(CLI::NonNegativeNumber);
  app.add_option("--seconds", o.seconds, "stop after S seconds (0 = no limit)")->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet", o.quiet, "print only the report, not every frame");
  app.add_flag("--json", o.json, "print the report as one JSON object");
  app.add_option("--max-packet", o.max_packet, "largest datagram accepted, bytes");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

// Feeds every datagram to `monitor` until --count frames or --seconds; returns the datagrams
// refused as larger than --max-packet.
std::uint64_t receive(const DumpOptions& o, jali::net::UdpSocket& socket, const std::string& where,
                      jali::net::StreamMonitor& monitor) {
  std::vector<std::byte> buffer(o.max_packet + 1);
  std::uint64_t oversized = 0;
  const std::int64_t start = jali::rt::steady_now_ns();
  for (;;) {
    if (o.count > 0 && monitor.frames() >= static_cast<std::uint64_t>(o.count)) break;
    int timeout = 100;
    if (o.seconds > 0) {
      const double left = o.seconds - static_cast<double>(jali::rt::steady_now_ns() - start) * 1e-9;
      if (left <= 0) break;
      timeout = std::min(100, static_cast<int>(left * 1000) + 1);
    }
    const long n = socket.receive(buffer, timeout);
    if (n == 0) continue;
    if (n == -1) throw std::runtime_error("receive failed on " + where);
    const std::int64_t arrival = jali::rt::unix_now_ns();
    if (n == -2) {
      monitor.on_datagram({}, arrival);
      continue;
    }
    if (static_cast<std::size_t>(n) > o.max_packet) {
      ++oversized;
      continue;
    }
    monitor.on_datagram(std::span<const std::byte>(buffer.data(), static_cast<std::size_t>(n)), arrival);
    std::fflush(stdout);
  }
  return oversized;
}

void print_json_report(const jali::net::StreamReport& r, std::uint64_t oversized) {
  nlohmann::json j = {{"frames", r.frames}, {"datagrams", r.datagrams}, {"malformed", r.malformed},
                      {"oversized", oversized}, {"sequenced", r.sequenced}, {"lost", r.lost},
                      {"reordered", r.reordered}, {"announcements", r.announcements},
                      {"seconds", r.seconds}, {"rate_fps", r.rate_fps}};
  auto opt = [&](const char* k, const std::optional<double>& v) { j[k] = v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  opt("jitter_p50_ms", r.jitter_p50_ms);
  opt("jitter_p99_ms", r.jitter_p99_ms);
  opt("jitter_max_ms", r.jitter_max_ms);
  opt("latency_p50_ms", r.latency_p50_ms);
  opt("latency_p99_ms", r.latency_p99_ms);
  std::printf("%s\n", j.dump().c_str());
}

void print_text_report(const jali::net::StreamReport& r, std::uint64_t oversized) {
  std::printf("report: %llu frames in %llu datagrams (%llu malformed, %llu oversized) over %.3f s\n",
              static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.datagrams),
              static_cast<unsigned long long>(r.malformed), static_cast<unsigned long long>(oversized), r.seconds);
  std::printf("rate: %.3f frames/s\n", r.rate_fps);
  if (r.sequenced > 0)
    std::printf("loss: %llu datagrams lost of %llu expected (sequence gaps), %llu reordered\n",
                static_cast<unsigned long long>(r.lost), static_cast<unsigned long long>(r.sequenced + r.lost),
                static_cast<unsigned long long>(r.reordered));
  else
    std::printf("loss: unknown (the stream carries no /jali/seq sequence numbers)\n");
  std::printf("jitter: p50 %s, p99 %s, max %s (|arrival spacing - time tag spacing|)\n",
              ms(r.jitter_p50_ms).c_str(), ms(r.jitter_p99_ms).c_str(), ms(r.jitter_max_ms).c_str());
  std::printf("latency: p50 %s, p99 %s (arrival - time tag)\n", ms(r.latency_p50_ms).c_str(),
              ms(r.latency_p99_ms).c_str());
}

int dump_main(int argc, char** argv) {
  DumpOptions o;
  if (const auto exit_code = parse_dump_options(argc, argv, o)) return *exit_code;
  const std::string where = (o.listen.find(':') != std::string::npos ? "[" + o.listen + "]" : o.listen) + ":" +
                            std::to_string(o.port);
  const jali::net::Endpoint local = jali::net::parse_endpoint(where, -1, "--listen/--port");
  jali::net::UdpSocket socket = jali::net::UdpSocket::bound(local);
  std::fprintf(stderr, "jali dump: listening on %s\n", socket.local_endpoint().to_string().c_str());

  jali::net::StreamMonitor monitor(o.quiet ? jali::net::StreamMonitor::FrameCallback{} : print_frame);
  const std::uint64_t oversized = receive(o, socket, where, monitor);
  monitor.finish();
  if (o.json) print_json_report(monitor.report(), oversized);
  else print_text_report(monitor.report(), oversized);
  return 0;
}

const jali::cli::CommandRegistration registration{
    "dump", "receive an OSC stream and report rate, jitter, loss and latency", dump_main};

}  // namespace
