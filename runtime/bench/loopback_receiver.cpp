#include "runtime/bench/loopback_receiver.h"

#include <sys/socket.h>

#include <array>
#include <cstring>

#include "net/time_tag.h"
#include "runtime/rt/thread_name.h"
#include "runtime/rt/wall_clock.h"

namespace jali::bench {

LoopbackReceiver::LoopbackReceiver() {
  socket_ = net::UdpSocket::bound(net::parse_endpoint("127.0.0.1:0", -1, "bench receiver"));
  // Hundreds of streams at 60 fps are tens of thousands of datagrams a second: a large receive
  // buffer keeps scheduling hiccups of this thread from turning into loss (the kernel may cap
  // it at net.core.rmem_max; loss is then counted, never hidden).
  const int bytes = 8 << 20;
  ::setsockopt(socket_.fd(), SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
  endpoint_ = socket_.local_endpoint();
  thread_ = std::thread([this] {
    rt::name_this_thread("jali-receiver");
    run();
  });
}

LoopbackReceiver::~LoopbackReceiver() { stop(); }

void LoopbackReceiver::stop() noexcept {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  thread_.join();
}

void LoopbackReceiver::run() noexcept {
  std::array<std::byte, 65536> buffer{};
  static constexpr char kBundle[8] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', '\0'};
  for (;;) {
    const long n = socket_.receive(buffer, 50);
    const std::int64_t now = rt::steady_now_ns();
    if (n == 0) {
      if (stopping_.load(std::memory_order_acquire)) return;  // idle and asked to stop: drained
      continue;
    }
    if (n < 0 && n != -2) continue;
    ++datagrams_;
    if (n < 16 || std::memcmp(buffer.data(), kBundle, 8) != 0) {
      ++malformed_;
      continue;
    }
    std::uint64_t ntp = 0;
    for (int i = 8; i < 16; ++i) ntp = (ntp << 8) | static_cast<std::uint8_t>(buffer[static_cast<std::size_t>(i)]);
    const std::int64_t sent_arrival = net::TimeTag{ntp}.to_unix_ns();
    latency_->record(now - sent_arrival);
  }
}

}  // namespace jali::bench
