#include "runtime/live/osc_ingest.h"

#include <atomic>
#include <stdexcept>

#include "net/ingest.h"
#include "net/osc_listener.h"
#include "net/udp_socket.h"

namespace jali::engine {

namespace {

constexpr std::size_t kMaxPacket = 4096;  // bytes; larger datagrams are dropped as oversized

net::ListenerConfig listener_config(const OscIngestConfig& c) {
  if (c.queue_capacity == 0) throw std::invalid_argument("OSC ingest: queue_capacity must be > 0");
  net::ListenerConfig l;
  l.local = net::parse_endpoint(c.listen, net::kIngestDefaultPort, "--listen");
  l.max_packet = kMaxPacket;
  l.receive_buffer = c.queue_capacity * kMaxPacket;
  return l;
}

StreamControl to_stream_control(const net::IngestControl& c) noexcept {
  switch (c.kind) {
    case net::ControlKind::JawOverride: return c.release ? StreamControl::jaw_release() : StreamControl::jaw(c.value);
    case net::ControlKind::LipOverride: return c.release ? StreamControl::lip_release() : StreamControl::lip(c.value);
    case net::ControlKind::LatencyMs: return StreamControl::latency(static_cast<double>(c.value) / 1000.0);
    case net::ControlKind::Mute: return StreamControl::mute(c.value != 0.0f);
  }
  return StreamControl::mute(false);  // not reached: decode_ingest makes only the kinds above
}

}  // namespace

// The sink runs on the listener thread: it only looks streams up and pushes into their
// lock-free queues, so a slow engine never stalls the socket (a full queue drops and counts).
struct OscIngest::Impl final : net::IngestSink {
  Impl(const OscIngestConfig& c, Engine& e)
      : engine(e), listener(listener_config(c), *this, false) {}

  void on_phoneme(const net::IngestPhoneme& p) noexcept override {
    if (p.stream >= engine.stream_count()) {
      unknown_stream.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const bool ok = engine.input(p.stream).push_phoneme(p.event, 0);  // 0: released on arrival
    (ok ? phonemes : dropped).fetch_add(1, std::memory_order_relaxed);
  }

  void on_control(const net::IngestControl& c) noexcept override {
    if (c.stream >= engine.stream_count()) {
      unknown_stream.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const bool ok = engine.input(c.stream).push_control(to_stream_control(c));
    (ok ? controls : dropped).fetch_add(1, std::memory_order_relaxed);
  }

  Engine& engine;
  std::atomic<std::uint64_t> phonemes{0}, controls{0}, unknown_stream{0}, dropped{0};
  net::OscListener listener;  // last: its thread (started later) may call the sink at once
};

OscIngest::OscIngest(const OscIngestConfig& config, Engine& engine)
    : impl_(std::make_unique<Impl>(config, engine)) {}

OscIngest::~OscIngest() { stop(); }

void OscIngest::start() { impl_->listener.start(); }

void OscIngest::stop() noexcept { impl_->listener.stop(); }

std::string OscIngest::description() const {
  return "OSC ingest on " + impl_->listener.local_endpoint().to_string();
}

std::uint16_t OscIngest::port() const noexcept { return impl_->listener.local_endpoint().port(); }

OscIngestStats OscIngest::stats() const {
  const net::IngestCounters& n = impl_->listener.counters();
  auto get = [](const std::atomic<std::uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  OscIngestStats s;
  s.packets = get(n.packets);
  s.malformed = get(n.malformed);
  s.oversized = get(n.oversized);
  s.unknown_address = get(n.unknown_address);
  s.bad_arguments = get(n.bad_arguments);
  s.bad_values = get(n.bad_values);
  s.phonemes = get(impl_->phonemes);
  s.controls = get(impl_->controls);
  s.unknown_stream = get(impl_->unknown_stream);
  s.dropped = get(impl_->dropped);
  return s;
}

}  // namespace jali::engine
