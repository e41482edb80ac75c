#pragma once
// LoopbackReceiver: the far end of `jali bench`'s network path. A thread of its own receives the
// OSC datagrams the bench sink sends to 127.0.0.1 and measures, per datagram, arrival minus the
// audio arrival instant the sender wrote into the bundle's time tag (steady_clock ns carried as
// if it were Unix ns: the bench's own convention, not the protocol's presentation time).
//
// Threads: construct, port(), stop() and the accessors after stop() on the control thread; the
// receive loop runs on the receiver's thread. Throws jali::InputError if the socket cannot open.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include "net/udp_socket.h"
#include "runtime/rt/latency_histogram.h"

namespace jali::bench {

class LoopbackReceiver {
 public:
  // Binds 127.0.0.1 on a free port and starts the thread. `read_every` 0: the thread sleeps in
  // the kernel until a datagram comes (each arrival wakes it: the receiver latency is exact).
  // > 0: once the socket is drained it sleeps that long before reading again, as a client that
  // reads its socket on a timer does; many streams then cost one wake per period instead of one
  // per datagram batch, and the latency includes up to that period.
  explicit LoopbackReceiver(std::chrono::microseconds read_every = std::chrono::microseconds{0});
  ~LoopbackReceiver();  // stop()
  LoopbackReceiver(const LoopbackReceiver&) = delete;
  LoopbackReceiver& operator=(const LoopbackReceiver&) = delete;

  const net::Endpoint& endpoint() const noexcept { return endpoint_; }
  // Joins the thread after draining what is queued in the socket (~50 ms idle). Idempotent.
  void stop() noexcept;

  // After stop().
  const rt::FineHistogram& latency() const noexcept { return *latency_; }  // ns, per bundle datagram
  std::uint64_t datagrams() const noexcept { return datagrams_; }
  std::uint64_t malformed() const noexcept { return malformed_; }

 private:
  void run() noexcept;

  net::UdpSocket socket_;
  net::Endpoint endpoint_;
  std::unique_ptr<rt::FineHistogram> latency_ = std::make_unique<rt::FineHistogram>();
  std::uint64_t datagrams_ = 0;
  std::uint64_t malformed_ = 0;
  std::chrono::microseconds read_every_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace jali::bench
