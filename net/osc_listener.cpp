#include "net/osc_listener.h"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <cstring>
#include <stdexcept>

namespace jali::net {

ListenerConfig ListenerConfig::loopback(std::uint16_t port) {
  ListenerConfig c;
  auto& a = reinterpret_cast<sockaddr_in&>(c.local.addr);
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  c.local.len = sizeof(sockaddr_in);
  return c;
}

OscListener::OscListener(ListenerConfig config, IngestSink& sink, bool start_thread)
    : socket_(UdpSocket::bound(config.local)),
      local_(socket_.local_endpoint()),
      sink_(sink),
      buffer_(config.max_packet + 1),  // one spare byte: a datagram that fills it is oversized
      max_packet_(config.max_packet) {
  // Best effort: a smaller buffer only means a shorter burst survives a descheduled thread.
  if (config.receive_buffer > 0) socket_.set_receive_buffer(config.receive_buffer);
  if (start_thread) start();
}

void OscListener::start() {
  if (started_) throw std::logic_error("OscListener::start: already started");
  started_ = true;
  thread_ = std::thread([this] { run(); });
}

OscListener::~OscListener() { stop(); }

void OscListener::stop() noexcept {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
}

void OscListener::run() noexcept {
  while (!stop_.load(std::memory_order_relaxed)) {
    // The timeout bounds how long stop() waits; there is no busy loop.
    const long n = socket_.receive(buffer_, 50);
    if (n == 0 || n == -1) continue;
    if (n == -2) {
      counters_.packets.fetch_add(1, std::memory_order_relaxed);
      counters_.malformed.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if (static_cast<std::size_t>(n) > max_packet_) {
      counters_.packets.fetch_add(1, std::memory_order_relaxed);
      counters_.oversized.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    decode_ingest(std::span<const std::byte>(buffer_.data(), static_cast<std::size_t>(n)), sink_, counters_);
  }
}

}  // namespace jali::net
