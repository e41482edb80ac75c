#pragma once
// Listens for ingest OSC (net/ingest.h) on one UDP port, on a thread of its own.
// Binds to loopback (127.0.0.1) unless the configuration names another address (the CLI's
// --listen), so nothing from the network reaches it by default. Datagrams larger than
// max_packet, malformed packets and invalid messages are dropped and counted (counters()).
#include <atomic>
#include <cstddef>
#include <memory>
#include <thread>
#include <vector>

#include "net/ingest.h"
#include "net/udp_socket.h"

namespace jali::net {

// Default ingest port for the CLI (our choice, next to the native publishing port 39570).
inline constexpr std::uint16_t kIngestDefaultPort = 39571;

struct ListenerConfig {
  Endpoint local;                  // where to listen; see loopback(port)
  std::size_t max_packet = 4096;   // bytes; larger datagrams are dropped as oversized
  std::size_t receive_buffer = 0;  // socket receive buffer in bytes (0: the system default)

  static ListenerConfig loopback(std::uint16_t port);  // 127.0.0.1:port (0 = any free port)
};

class OscListener {
 public:
  // Binds and starts the thread; sink is called on that thread and must outlive the listener.
  // Throws jali::InputError when the address cannot be bound.
  OscListener(ListenerConfig config, IngestSink& sink) : OscListener(config, sink, true) {}
  // As above; start_thread false: bound only (datagrams wait in the socket) until start().
  OscListener(ListenerConfig config, IngestSink& sink, bool start_thread);
  ~OscListener();  // stop()
  OscListener(const OscListener&) = delete;
  OscListener& operator=(const OscListener&) = delete;

  void start();          // starts the thread; throws std::logic_error if it ever ran
  void stop() noexcept;  // blocks until the thread has exited (at most ~50 ms); idempotent
  const IngestCounters& counters() const noexcept { return counters_; }
  Endpoint local_endpoint() const { return local_; }  // the bound address (real port)

 private:
  void run() noexcept;
  UdpSocket socket_;
  Endpoint local_;
  IngestSink& sink_;
  std::vector<std::byte> buffer_;
  std::size_t max_packet_;
  IngestCounters counters_;
  std::atomic<bool> stop_{false};
  bool started_ = false;  // control thread
  std::thread thread_;
};

}  // namespace jali::net
