#pragma once
// DatagramBatch: datagrams gathered for one socket and sent together, UdpSocket::kMaxBatch per
// system call. A sender with many frames due at once (hundreds of streams at 60 fps) then pays
// the system call's fixed cost once per batch, not once per datagram; the datagrams on the wire
// are exactly the same, in the same order.
//
// The owner adds datagrams as an encoder produces them (they are copied: an encoder reuses its
// buffer) and calls send() when it has nothing more ready, so no datagram waits for later ones.
// A full batch sends itself from add(). Storage is allocated once, at construction.
// One thread at a time.
#include <cstddef>
#include <span>
#include <vector>

#include "net/udp_socket.h"

namespace jali::net {

class DatagramBatch {
 public:
  // max_bytes: room for the datagrams' bytes (at least the largest datagram).
  DatagramBatch(UdpSocket& socket, std::size_t max_bytes = 64 * 1024);

  // Copies the datagram into the batch, sending the batch first when it has no room for it
  // (returns true then: what was added before has been sent). `to` must stay valid until the
  // batch is sent. A datagram larger than max_bytes is sent alone, after the batch.
  bool add(std::span<const std::byte> datagram, const Endpoint& to, SendCounts& counts) noexcept;
  // Sends what was added (nothing if empty). Outcomes are added to counts.
  void send(SendCounts& counts) noexcept;

  std::size_t size() const noexcept { return count_; }

 private:
  UdpSocket* socket_;
  std::vector<std::byte> bytes_;
  std::size_t used_ = 0;
  OutgoingDatagram datagrams_[UdpSocket::kMaxBatch];
  std::size_t count_ = 0;
};

}  // namespace jali::net
