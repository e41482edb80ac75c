#pragma once
// UDP endpoints and sockets (IPv4 and IPv6). Sockets are non-blocking; a send that would block
// is reported, never waited for. Endpoint parsing and socket creation happen at configuration
// time and throw jali::InputError; send/receive return status values.
// A socket is owned by one thread at a time (the publisher or listener thread).
#include <sys/socket.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace jali::net {

struct Endpoint {
  sockaddr_storage addr{};
  socklen_t len = 0;

  int family() const noexcept { return addr.ss_family; }
  std::uint16_t port() const noexcept;
  std::string to_string() const;  // "127.0.0.1:9000" or "[::1]:9000"
  bool is_loopback() const noexcept;
};

// "HOST:PORT", "[IPV6]:PORT", "PORT" (→ loopback) or "HOST" (→ default_port; -1 = port required).
// HOST may be a name ("localhost") resolved once here, at configuration time.
// Throws jali::InputError naming `what` (e.g. "--osc") on a bad spelling or unknown host.
Endpoint parse_endpoint(std::string_view text, int default_port = -1, std::string_view what = "endpoint");

// Outcomes of sending several datagrams, one count per datagram.
struct SendCounts {
  std::uint64_t sent = 0;
  std::uint64_t would_block = 0;  // the socket buffer was full
  std::uint64_t errors = 0;       // any other failure (e.g. no route)
};

struct OutgoingDatagram {
  std::span<const std::byte> bytes;
  const Endpoint* to = nullptr;
};

// A receive slot: the caller's buffer; receive_many() fills size (the datagram's real length,
// > buffer.size() when it was truncated; 0 for an empty datagram) and from.
struct ReceivedDatagram {
  std::span<std::byte> buffer;
  std::size_t size = 0;
  Endpoint from;
};

class UdpSocket {
 public:
  enum class SendResult : std::uint8_t { Sent, WouldBlock, Error };
  // Datagrams one send_many()/receive_many() system call handles at most.
  static constexpr std::size_t kMaxBatch = 64;

  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&& o) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // An unbound socket for sending to endpoints of this family. Throws InputError.
  static UdpSocket for_sending(int family);
  // A socket bound to `local` (port 0 = any free port). Throws InputError (e.g. port in use).
  static UdpSocket bound(const Endpoint& local);

  bool valid() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }
  Endpoint local_endpoint() const;
  // SO_RCVBUF: how many bytes of datagrams the kernel keeps while the owner is not reading
  // (Linux doubles the value and caps it at net.core.rmem_max). False if refused.
  bool set_receive_buffer(std::size_t bytes) noexcept;

  // Non-blocking; never waits.
  SendResult send_to(std::span<const std::byte> datagram, const Endpoint& to) noexcept;
  // The same for each datagram in order, kMaxBatch per system call (sendmmsg) instead of one
  // each: on a paravirtualised VM a system call costs about a microsecond before any work.
  // Every datagram's outcome is added to counts; one that would block does not stop the rest.
  void send_many(std::span<const OutgoingDatagram> datagrams, SendCounts& counts) noexcept;

  // Waits up to timeout_ms (0 = poll, -1 = forever) for one datagram. Returns its real size
  // (which may exceed buffer.size(): the datagram was truncated, treat as oversized), 0 on
  // timeout, -1 on error, -2 for an empty (zero-length) datagram. from receives the sender.
  long receive(std::span<std::byte> buffer, int timeout_ms, Endpoint* from = nullptr) noexcept;
  // Takes the datagrams already queued, up to min(slots.size(), kMaxBatch), in one system call
  // (recvmmsg); waits up to timeout_ms only when none is queued. Returns how many slots were
  // filled, 0 on timeout, -1 on error.
  int receive_many(std::span<ReceivedDatagram> slots, int timeout_ms) noexcept;

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace jali::net
