#include "net/udp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <utility>

#include "coarticulation/vocabulary/input_error.h"

namespace jali::net {

std::uint16_t Endpoint::port() const noexcept {
  if (addr.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in&>(addr).sin_port);
  if (addr.ss_family == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6&>(addr).sin6_port);
  return 0;
}

std::string Endpoint::to_string() const {
  char host[INET6_ADDRSTRLEN] = {};
  if (addr.ss_family == AF_INET) {
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in&>(addr).sin_addr, host, sizeof host);
    return std::string(host) + ":" + std::to_string(port());
  }
  if (addr.ss_family == AF_INET6) {
    inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6&>(addr).sin6_addr, host, sizeof host);
    return "[" + std::string(host) + "]:" + std::to_string(port());
  }
  return "(none)";
}

bool Endpoint::is_loopback() const noexcept {
  if (addr.ss_family == AF_INET)
    return (ntohl(reinterpret_cast<const sockaddr_in&>(addr).sin_addr.s_addr) >> 24) == 127;
  if (addr.ss_family == AF_INET6)
    return IN6_IS_ADDR_LOOPBACK(&reinterpret_cast<const sockaddr_in6&>(addr).sin6_addr);
  return false;
}

Endpoint parse_endpoint(std::string_view text, int default_port, std::string_view what) {
  const std::string w(what);
  auto bad = [&](const std::string& why) {
    return InputError(w + " '" + std::string(text) + "': " + why);
  };
  std::string_view host = text;
  std::string_view port_text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos) throw bad("expected '[IPv6]:PORT'");
    host = text.substr(1, close - 1);
    const auto rest = text.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') throw bad("expected ':' after ']'");
      port_text = rest.substr(1);
    }
  } else if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    if (text.find(':') != colon) throw bad("an IPv6 address needs brackets: '[::1]:PORT'");
    host = text.substr(0, colon);
    port_text = text.substr(colon + 1);
  } else if (!text.empty() && text.find_first_not_of("0123456789") == std::string_view::npos) {
    host = "127.0.0.1";
    port_text = text;
  }
  int port = default_port;
  if (!port_text.empty() || port < 0) {
    int p = -1;
    const auto [ptr, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), p);
    if (port_text.empty() || ec != std::errc() || ptr != port_text.data() + port_text.size() || p < 0 ||
        p > 65535)
      throw bad("expected HOST:PORT with PORT in 0..65535");
    port = p;
  }
  if (host.empty()) throw bad("expected a host before ':'");

  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const std::string h(host);
  const std::string p = std::to_string(port);
  if (const int rc = getaddrinfo(h.c_str(), p.c_str(), &hints, &res); rc != 0 || res == nullptr)
    throw bad(std::string("cannot resolve host: ") + gai_strerror(rc));
  Endpoint e;
  std::memcpy(&e.addr, res->ai_addr, res->ai_addrlen);
  e.len = static_cast<socklen_t>(res->ai_addrlen);
  freeaddrinfo(res);
  return e;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
  }
  return *this;
}

UdpSocket UdpSocket::for_sending(int family) {
  const int fd = ::socket(family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw InputError(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  return UdpSocket(fd);
}

UdpSocket UdpSocket::bound(const Endpoint& local) {
  UdpSocket s = for_sending(local.family());
  if (local.family() == AF_INET6) {
    const int only = 1;  // "[::1]:P" means IPv6 only; IPv4 needs its own --listen
    setsockopt(s.fd_, IPPROTO_IPV6, IPV6_V6ONLY, &only, sizeof only);
  }
  if (::bind(s.fd_, reinterpret_cast<const sockaddr*>(&local.addr), local.len) != 0)
    throw InputError("cannot listen on " + local.to_string() + ": " + std::strerror(errno));
  return s;
}

bool UdpSocket::set_receive_buffer(std::size_t bytes) noexcept {
  const int size = bytes > static_cast<std::size_t>(INT32_MAX / 2) ? INT32_MAX / 2 : static_cast<int>(bytes);
  return setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size) == 0;
}

Endpoint UdpSocket::local_endpoint() const {
  Endpoint e;
  e.len = sizeof e.addr;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&e.addr), &e.len) != 0) e.len = 0;
  return e;
}

UdpSocket::SendResult UdpSocket::send_to(std::span<const std::byte> datagram, const Endpoint& to) noexcept {
  const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&to.addr), to.len);
  if (n == static_cast<ssize_t>(datagram.size())) return SendResult::Sent;
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) return SendResult::WouldBlock;
  return SendResult::Error;
}

void UdpSocket::send_many(std::span<const OutgoingDatagram> datagrams, SendCounts& counts) noexcept {
  mmsghdr headers[kMaxBatch];
  iovec parts[kMaxBatch];
  while (!datagrams.empty()) {
    const std::size_t n = std::min(datagrams.size(), kMaxBatch);
    for (std::size_t i = 0; i < n; ++i) {
      const OutgoingDatagram& d = datagrams[i];
      parts[i] = {const_cast<std::byte*>(d.bytes.data()), d.bytes.size()};
      headers[i] = {};
      headers[i].msg_hdr.msg_iov = &parts[i];
      headers[i].msg_hdr.msg_iovlen = 1;
      headers[i].msg_hdr.msg_name = const_cast<sockaddr_storage*>(&d.to->addr);
      headers[i].msg_hdr.msg_namelen = d.to->len;
    }
    // sendmmsg stops at the first datagram that fails: count it by errno and go on after it.
    std::size_t done = 0;
    while (done < n) {
      const int r = ::sendmmsg(fd_, headers + done, static_cast<unsigned>(n - done), MSG_DONTWAIT | MSG_NOSIGNAL);
      if (r > 0) {
        for (int i = 0; i < r; ++i) {
          const std::size_t k = done + static_cast<std::size_t>(i);
          (headers[k].msg_len == datagrams[k].bytes.size() ? counts.sent : counts.errors) += 1;
        }
        done += static_cast<std::size_t>(r);
        continue;
      }
      if (r < 0 && errno == EINTR) continue;
      (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) ? counts.would_block : counts.errors) += 1;
      ++done;
    }
    datagrams = datagrams.subspan(n);
  }
}

int UdpSocket::receive_many(std::span<ReceivedDatagram> slots, int timeout_ms) noexcept {
  const std::size_t n = std::min(slots.size(), kMaxBatch);
  if (n == 0) return 0;
  mmsghdr headers[kMaxBatch];
  iovec parts[kMaxBatch];
  for (std::size_t i = 0; i < n; ++i) {
    parts[i] = {slots[i].buffer.data(), slots[i].buffer.size()};
    headers[i] = {};
    headers[i].msg_hdr.msg_iov = &parts[i];
    headers[i].msg_hdr.msg_iovlen = 1;
    headers[i].msg_hdr.msg_name = &slots[i].from.addr;
    headers[i].msg_hdr.msg_namelen = sizeof slots[i].from.addr;
  }
  // Look first, wait only when nothing is queued: under load the poll would be a second system
  // call per batch that finds what the first would have.
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int r = ::recvmmsg(fd_, headers, static_cast<unsigned>(n), MSG_DONTWAIT | MSG_TRUNC, nullptr);
    if (r > 0) {
      for (int i = 0; i < r; ++i) {
        ReceivedDatagram& d = slots[static_cast<std::size_t>(i)];
        // MSG_TRUNC: a truncated datagram's msg_len is its real length (MSG_TRUNC in msg_flags).
        d.size = headers[i].msg_len;
        d.from.len = headers[i].msg_hdr.msg_namelen;
      }
      return r;
    }
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return -1;
    if (attempt == 1) return 0;
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready == 0) return 0;
    if (ready < 0) return errno == EINTR ? 0 : -1;
  }
  return 0;
}

long UdpSocket::receive(std::span<std::byte> buffer, int timeout_ms, Endpoint* from) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return 0;
  if (r < 0) return errno == EINTR ? 0 : -1;
  Endpoint scratch;
  Endpoint& src = from != nullptr ? *from : scratch;
  src.len = sizeof src.addr;
  // MSG_TRUNC makes recvfrom return the datagram's real length, so oversize is detectable.
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&src.addr), &src.len);
  if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? 0 : -1;
  return n == 0 ? -2 : static_cast<long>(n);
}

}  // namespace jali::net
