#pragma once
// LoopbackReceiver: the far end of `jali bench`'s network path. A thread of its own receives the
// OSC datagrams the OSC sink sends to 127.0.0.1 and notes, per bundle datagram, its time tag
// and when the receive call that took it returned. After the run latency() matches each to the
// frame that carried that tag (SendTiming) and measures arrival here minus the frame's audio
// arrival. (Frames of two streams with one presentation instant share a tag; a datagram of
// theirs is matched to the first, whose audio arrived within microseconds of the other's.)
//
// Threads: construct, port(), stop() and the accessors after stop() on the control thread; the
// receive loop runs on the receiver's thread. Throws jali::InputError if the socket cannot open.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "net/udp_socket.h"
#include "runtime/rt/latency_histogram.h"
#include "tools/bench/send_timing.h"

namespace jali::bench {

class LoopbackReceiver {
 public:
  // Binds 127.0.0.1 on a free port and starts the thread. `read_every` 0: the thread sleeps in
  // the kernel until a datagram comes (each arrival wakes it: the receiver latency is exact).
  // > 0: once the socket is drained it sleeps that long before reading again, as a client that
  // reads its socket on a timer does; many streams then cost one wake per period instead of one
  // per datagram batch, and the latency includes up to that period.
  // `expected_datagrams`: room reserved for the notes, so the thread seldom reallocates.
  explicit LoopbackReceiver(std::chrono::microseconds read_every = std::chrono::microseconds{0},
                            std::size_t expected_datagrams = 0);
  ~LoopbackReceiver();  // stop()
  LoopbackReceiver(const LoopbackReceiver&) = delete;
  LoopbackReceiver& operator=(const LoopbackReceiver&) = delete;

  const net::Endpoint& endpoint() const noexcept { return endpoint_; }
  // Joins the thread after draining what is queued in the socket (~50 ms idle). Idempotent.
  void stop() noexcept;

  // After stop(). Receive instant − audio arrival of the frame sent with the datagram's tag, ns,
  // per bundle datagram (datagrams whose tag no frame had are left out: unmatched()).
  rt::FineHistogram latency(const std::vector<SentFrame>& sent);
  std::uint64_t datagrams() const noexcept { return datagrams_; }
  std::uint64_t malformed() const noexcept { return malformed_; }
  std::uint64_t unmatched() const noexcept { return unmatched_; }  // known after latency()

 private:
  void run() noexcept;

  net::UdpSocket socket_;
  net::Endpoint endpoint_;
  struct Received {
    std::uint64_t tag_ntp;
    std::int64_t at_ns;
  };
  std::vector<Received> received_;
  std::uint64_t datagrams_ = 0;
  std::uint64_t malformed_ = 0;
  std::uint64_t unmatched_ = 0;
  std::chrono::microseconds read_every_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace jali::bench
