#include "runtime/sinks/frame_sender.h"

#include <netinet/in.h>

#include "runtime/rt/wall_clock.h"

namespace jali::sinks {

FrameSender::FrameSender(SenderConfig config) : observer_(config.observer) {
  destinations_.reserve(config.destinations.size());
  for (auto& d : config.destinations) {
    const bool v6 = d.endpoint.family() == AF_INET6;
    net::UdpSocket& s = v6 ? v6_ : v4_;
    if (!s.valid()) s = net::UdpSocket::for_sending(d.endpoint.family());
    destinations_.push_back({d.endpoint, net::FrameEncoder(std::move(d.encoder)), v6 ? &v6_batch_ : &v4_batch_});
  }
  steady_to_unix_ns_ = rt::unix_now_ns() - rt::steady_now_ns();
  gatherer_.sender = this;
}

void FrameSender::Gatherer::on_datagram(std::span<const std::byte> datagram) noexcept {
  FrameSender& s = *sender;
  // A full batch sent itself: the frames added before this one are out, unless some of their
  // datagrams wait in the other address family's batch.
  if (dest->batch->add(datagram, dest->endpoint, s.send_counts_) && s.observer_ != nullptr &&
      (dest->batch == &s.v4_batch_ ? s.v6_batch_ : s.v4_batch_).size() == 0)
    s.report_sent(s.pending_);
}

void FrameSender::add(const Frame& frame, std::int64_t present_steady_ns) noexcept {
  if (pending_ == kMaxPending) flush();
  std::int64_t present = present_steady_ns != 0 ? present_steady_ns : frame.emit_ns;
  if (present == 0) present = rt::steady_now_ns();
  const net::TimeTag tag = net::TimeTag::from_unix_ns(to_unix_ns(present));
  if (observer_ != nullptr) pending_frames_[pending_] = {frame, tag};
  for (auto& d : destinations_) {
    gatherer_.dest = &d;
    if (d.encoder.encode(frame, tag, gatherer_) < 0)
      encode_errors_.store(encode_errors_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  ++pending_;
  frames_added_.store(frames_added_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

void FrameSender::flush() noexcept {
  v4_batch_.send(send_counts_);
  v6_batch_.send(send_counts_);
  publish_counts();
  report_sent(pending_);
  // Published once sent, so a reader that sees a frame counted sees its datagrams counted.
  frames_sent_.store(frames_sent_.load(std::memory_order_relaxed) + pending_, std::memory_order_release);
  pending_ = 0;
  reported_ = 0;
}

void FrameSender::publish_counts() noexcept {
  datagrams_sent_.store(send_counts_.sent, std::memory_order_relaxed);
  datagrams_dropped_.store(send_counts_.would_block, std::memory_order_relaxed);
  send_errors_.store(send_counts_.errors, std::memory_order_relaxed);
}

void FrameSender::report_sent(std::size_t upto) noexcept {
  if (observer_ == nullptr) return;
  const std::int64_t now = rt::steady_now_ns();
  for (; reported_ < upto; ++reported_) observer_->on_sent(pending_frames_[reported_].frame, pending_frames_[reported_].tag, now);
}

PublisherStats FrameSender::stats() const noexcept {
  auto r = [](const std::atomic<std::uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  // Braced initialisers are evaluated in order: frames_sent_ (acquire) before the datagram
  // counts, which were stored before it.
  return {r(frames_added_), 0, frames_sent_.load(std::memory_order_acquire), r(datagrams_sent_),
          r(datagrams_dropped_), r(send_errors_), r(encode_errors_)};
}

}  // namespace jali::sinks
