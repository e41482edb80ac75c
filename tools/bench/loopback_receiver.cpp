#include "tools/bench/loopback_receiver.h"

#include <sys/socket.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include "runtime/rt/thread_name.h"
#include "runtime/rt/wall_clock.h"

namespace jali::bench {

LoopbackReceiver::LoopbackReceiver(std::chrono::microseconds read_every, std::size_t expected_datagrams)
    : read_every_(read_every) {
  received_.reserve(expected_datagrams);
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
  // Up to kMaxBatch datagrams per system call: at hundreds of streams this thread would
  // otherwise spend more on the calls (a poll and a recvfrom each) than on the datagrams.
  constexpr std::size_t kSlotBytes = 2048;  // the bench's bundles are at most 1200 bytes
  std::vector<std::byte> storage(net::UdpSocket::kMaxBatch * kSlotBytes);
  std::array<net::ReceivedDatagram, net::UdpSocket::kMaxBatch> slots;
  for (std::size_t i = 0; i < slots.size(); ++i)
    slots[i].buffer = std::span<std::byte>(storage.data() + i * kSlotBytes, kSlotBytes);
  static constexpr char kBundle[8] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', '\0'};
  const bool on_timer = read_every_.count() > 0;
  for (;;) {
    // Asked to stop, it waits in the kernel either way: what is still in flight arrives.
    const bool stopping = stopping_.load(std::memory_order_acquire);
    const int n = socket_.receive_many(slots, on_timer && !stopping ? 0 : 50);
    const std::int64_t now = rt::steady_now_ns();
    if (n == 0) {
      if (stopping) return;  // idle and asked to stop: drained
      if (on_timer) std::this_thread::sleep_for(read_every_);
      continue;
    }
    if (n < 0) continue;
    for (int k = 0; k < n; ++k) {
      const net::ReceivedDatagram& d = slots[static_cast<std::size_t>(k)];
      ++datagrams_;
      if (d.size < 16 || d.size > d.buffer.size() || std::memcmp(d.buffer.data(), kBundle, 8) != 0) {
        ++malformed_;
        continue;
      }
      std::uint64_t ntp = 0;
      for (std::size_t i = 8; i < 16; ++i) ntp = (ntp << 8) | static_cast<std::uint8_t>(d.buffer[i]);
      received_.push_back({ntp, now});
    }
  }
}

rt::FineHistogram LoopbackReceiver::latency(const std::vector<SentFrame>& sent) {
  std::vector<SentFrame> by_tag(sent);
  std::stable_sort(by_tag.begin(), by_tag.end(),
                   [](const SentFrame& a, const SentFrame& b) { return a.tag_ntp < b.tag_ntp; });
  rt::FineHistogram h;
  unmatched_ = 0;
  for (const Received& r : received_) {
    const auto it = std::lower_bound(by_tag.begin(), by_tag.end(), r.tag_ntp,
                                     [](const SentFrame& f, std::uint64_t tag) { return f.tag_ntp < tag; });
    if (it == by_tag.end() || it->tag_ntp != r.tag_ntp) {
      ++unmatched_;
      continue;
    }
    h.record(r.at_ns - it->audio_arrival_ns);
  }
  return h;
}

}  // namespace jali::bench
