// Datagrams sent and received several per system call (UdpSocket::send_many / receive_many,
// DatagramBatch): the same datagrams, in the same order, with every outcome counted.
#include <catch2/catch.hpp>

#include <netinet/in.h>

#include <chrono>
#include <cstring>
#include <vector>

#include "net/datagram_batch.h"
#include "net/udp_socket.h"

using namespace jali::net;
using namespace std::chrono_literals;

namespace {

// Datagram k: its size and every byte depend on k, so a swap, a cut or a mix-up shows.
std::vector<std::byte> datagram_bytes(std::size_t k, std::size_t size) {
  std::vector<std::byte> d(size);
  for (std::size_t i = 0; i < size; ++i) d[i] = static_cast<std::byte>((k * 31 + i * 7) & 0xff);
  return d;
}

// Everything queued on `s` until `count` datagrams came or a second passed.
std::vector<std::vector<std::byte>> receive_all(UdpSocket& s, std::size_t count) {
  std::vector<std::vector<std::byte>> got;
  constexpr std::size_t kSlot = 8192;
  std::vector<std::byte> storage(UdpSocket::kMaxBatch * kSlot);
  std::vector<ReceivedDatagram> slots(UdpSocket::kMaxBatch);
  for (std::size_t i = 0; i < slots.size(); ++i) slots[i].buffer = std::span<std::byte>(storage.data() + i * kSlot, kSlot);
  const auto end = std::chrono::steady_clock::now() + 1s;
  while (got.size() < count && std::chrono::steady_clock::now() < end) {
    const int n = s.receive_many(slots, 50);
    REQUIRE(n >= 0);
    for (int k = 0; k < n; ++k) {
      const ReceivedDatagram& d = slots[static_cast<std::size_t>(k)];
      REQUIRE(d.size <= d.buffer.size());
      got.emplace_back(d.buffer.begin(), d.buffer.begin() + static_cast<std::ptrdiff_t>(d.size));
    }
  }
  return got;
}

UdpSocket receiver() {
  UdpSocket s = UdpSocket::bound(parse_endpoint("127.0.0.1:0"));
  REQUIRE(s.set_receive_buffer(4 << 20));
  return s;
}

}  // namespace

TEST_CASE("send_many sends every datagram in order, more than one system call's worth", "[udp_batch]") {
  UdpSocket rx = receiver();
  const Endpoint to = rx.local_endpoint();
  UdpSocket tx = UdpSocket::for_sending(AF_INET);
  constexpr std::size_t kCount = 3 * UdpSocket::kMaxBatch + 5;
  std::vector<std::vector<std::byte>> sent;
  std::vector<OutgoingDatagram> out;
  for (std::size_t k = 0; k < kCount; ++k) sent.push_back(datagram_bytes(k, 1 + (k * 37) % 1200));
  for (const auto& d : sent) out.push_back({d, &to});
  SendCounts counts;
  tx.send_many(out, counts);
  CHECK(counts.sent == kCount);
  CHECK(counts.would_block == 0);
  CHECK(counts.errors == 0);
  const auto got = receive_all(rx, kCount);
  REQUIRE(got.size() == kCount);
  for (std::size_t k = 0; k < kCount; ++k) CHECK(got[k] == sent[k]);
}

TEST_CASE("a datagram the kernel refuses is counted and the rest still go", "[udp_batch]") {
  UdpSocket rx = receiver();
  const Endpoint good = rx.local_endpoint();
  // Broadcast without SO_BROADCAST: refused with EACCES, a failure that is not "would block".
  const Endpoint refused = parse_endpoint("255.255.255.255:9");
  UdpSocket tx = UdpSocket::for_sending(AF_INET);
  const auto a = datagram_bytes(1, 40), b = datagram_bytes(2, 50), c = datagram_bytes(3, 60);
  const std::vector<OutgoingDatagram> out = {{a, &good}, {b, &refused}, {c, &good}, {b, &refused}};
  SendCounts counts;
  tx.send_many(out, counts);
  CHECK(counts.sent == 2);
  CHECK(counts.errors == 2);
  CHECK(counts.would_block == 0);
  const auto got = receive_all(rx, 2);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == a);
  CHECK(got[1] == c);
}

TEST_CASE("receive_many: truncation and empty datagrams are visible, a quiet socket times out", "[udp_batch]") {
  UdpSocket rx = receiver();
  const Endpoint to = rx.local_endpoint();
  UdpSocket tx = UdpSocket::for_sending(AF_INET);
  std::vector<ReceivedDatagram> slots(4);
  std::vector<std::byte> storage(4 * 100);
  for (std::size_t i = 0; i < slots.size(); ++i) slots[i].buffer = std::span<std::byte>(storage.data() + i * 100, 100);

  const auto start = std::chrono::steady_clock::now();
  CHECK(rx.receive_many(slots, 30) == 0);
  CHECK(std::chrono::steady_clock::now() - start >= 25ms);

  const auto big = datagram_bytes(9, 300), small = datagram_bytes(4, 20);
  const std::vector<OutgoingDatagram> out = {{big, &to}, {{}, &to}, {small, &to}};
  SendCounts counts;
  tx.send_many(out, counts);
  REQUIRE(counts.sent == 3);
  int n = 0;
  for (int tries = 0; tries < 20 && n < 3; ++tries) {
    const int r = rx.receive_many(std::span<ReceivedDatagram>(slots).subspan(static_cast<std::size_t>(n)), 50);
    REQUIRE(r >= 0);
    n += r;
  }
  REQUIRE(n == 3);
  CHECK(slots[0].size == 300);  // the real length: more than the 100-byte slot holds
  CHECK(std::memcmp(slots[0].buffer.data(), big.data(), 100) == 0);
  CHECK(slots[1].size == 0);
  CHECK(slots[2].size == 20);
  CHECK(std::memcmp(slots[2].buffer.data(), small.data(), 20) == 0);
  CHECK(slots[2].from.port() == tx.local_endpoint().port());
}

TEST_CASE("a batch sends itself when full, by count or by bytes, and keeps the order", "[udp_batch]") {
  UdpSocket rx = receiver();
  const Endpoint to = rx.local_endpoint();
  UdpSocket tx = UdpSocket::for_sending(AF_INET);
  DatagramBatch batch(tx, 4096);
  SendCounts counts;
  std::vector<std::vector<std::byte>> sent;
  std::vector<std::size_t> sent_first;  // the indices at which add() reported sending the batch
  // 100 small datagrams (the count fills first), then 1000-byte ones (the bytes fill first),
  // then one larger than the whole batch (sent alone, after what was added before it).
  for (std::size_t k = 0; k < 100; ++k) sent.push_back(datagram_bytes(k, 10));
  for (std::size_t k = 100; k < 110; ++k) sent.push_back(datagram_bytes(k, 1000));
  sent.push_back(datagram_bytes(110, 5000));
  sent.push_back(datagram_bytes(111, 10));
  for (std::size_t k = 0; k < sent.size(); ++k) {
    if (batch.add(sent[k], to, counts)) sent_first.push_back(k);
    CHECK(batch.size() <= UdpSocket::kMaxBatch);
  }
  CHECK(batch.size() == 1);
  batch.send(counts);
  CHECK(batch.size() == 0);
  // The 65th datagram found the batch full; each 1000-byte one after 4 KiB; the 5000-byte one.
  REQUIRE(sent_first.size() >= 4);
  CHECK(sent_first[0] == UdpSocket::kMaxBatch);
  CHECK(sent_first.back() == 110);
  CHECK(counts.sent == sent.size());
  CHECK(counts.errors == 0);
  const auto got = receive_all(rx, sent.size());
  REQUIRE(got.size() == sent.size());
  for (std::size_t k = 0; k < sent.size(); ++k) CHECK(got[k] == sent[k]);
}
