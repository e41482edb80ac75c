#include "tools/bench/udp_bench_sink.h"

#include <sys/socket.h>

#include "net/profile.h"
#include "net/time_tag.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/rt/wall_clock.h"

namespace jali::bench {
namespace {

net::EncoderConfig encoder_config(const std::string& profile, double fps, double latency_ms) {
  net::EncoderConfig c;
  c.profile = net::find_profile(profile);
  if (c.profile == nullptr) throw InputError("--profile: unknown profile '" + profile + "'");
  c.fps = static_cast<float>(fps);
  c.latency_ms = static_cast<float>(latency_ms);
  return c;
}

}  // namespace

UdpBenchSink::UdpBenchSink(const net::Endpoint& to, const std::string& profile, double fps, double latency_ms)
    : to_(to),
      socket_(net::UdpSocket::for_sending(to.family())),
      batch_(socket_),
      encoder_(encoder_config(profile, fps, latency_ms)) {
  // A batch holds at most kMaxBatch datagrams, each frame has at least one.
  unsent_arrivals_.reserve(net::UdpSocket::kMaxBatch);
  const int bytes = 4 << 20;
  ::setsockopt(socket_.fd(), SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes);
}

void UdpBenchSink::write(std::span<const Frame> frames) {
  for (const Frame& f : frames) {
    ++frames_;
    engine_->record(f.emit_ns - f.audio_arrival_ns);
    if (encoder_.encode(f, net::TimeTag::from_unix_ns(f.audio_arrival_ns), *this) < 0) ++encode_errors_;
    unsent_arrivals_.push_back(f.audio_arrival_ns);
  }
  // Nothing more is ready: no frame waits for later ones.
  batch_.send(counts_);
  record_sent();
}

void UdpBenchSink::on_datagram(std::span<const std::byte> datagram) noexcept {
  if (batch_.add(datagram, to_, counts_)) record_sent();
}

void UdpBenchSink::record_sent() noexcept {
  const std::int64_t now = rt::steady_now_ns();
  for (const std::int64_t arrival : unsent_arrivals_) send_->record(now - arrival);
  unsent_arrivals_.clear();
}

}  // namespace jali::bench
