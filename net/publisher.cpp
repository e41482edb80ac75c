#include "net/publisher.h"

#include <netinet/in.h>

#include "net/datagram_batch.h"
#include "runtime/rt/spsc_ring.h"
#include "runtime/rt/wall_clock.h"

namespace jali::net {

namespace {
struct Item {
  Frame frame;
  std::int64_t present_steady_ns = 0;
  bool stop = false;  // sentinel: the thread drains up to here and exits
};
}  // namespace

struct Publisher::Impl {
  struct Destination {
    Endpoint endpoint;
    FrameEncoder encoder;
    DatagramBatch* batch;  // of the socket for its address family
  };
  // The sink the encoders write into: gathers each datagram into its socket's batch.
  struct Sender final : DatagramSink {
    Impl* impl = nullptr;
    Destination* dest = nullptr;
    void on_datagram(std::span<const std::byte> d) noexcept override {
      dest->batch->add(d, dest->endpoint, impl->send_counts);
    }
  };

  // Sends both batches and publishes the counts.
  void send_batches() noexcept {
    v4_batch.send(send_counts);
    v6_batch.send(send_counts);
    datagrams_sent.store(send_counts.sent, std::memory_order_relaxed);
    datagrams_dropped.store(send_counts.would_block, std::memory_order_relaxed);
    send_errors.store(send_counts.errors, std::memory_order_relaxed);
  }

  explicit Impl(std::size_t capacity) : queue(capacity) {}

  // Producer: queues an item and wakes the publisher thread if it sleeps (a futex wake only then).
  bool push(const Item& item) noexcept {
    if (!queue.try_push(item)) return false;
    bell.fetch_add(1, std::memory_order_release);
    bell.notify_one();
    return true;
  }
  // Publisher thread: blocks until an item is available, then pops it.
  void pop_wait(Item& out) noexcept {
    for (;;) {
      const std::uint32_t seen = bell.load(std::memory_order_acquire);
      if (queue.try_pop(out)) return;
      bell.wait(seen, std::memory_order_acquire);  // returns at once if a push rang since `seen`
    }
  }

  rt::SpscRing<Item> queue;
  alignas(64) std::atomic<std::uint32_t> bell{0};
  UdpSocket v4, v6;
  DatagramBatch v4_batch{v4}, v6_batch{v6};
  SendCounts send_counts;  // publisher thread; published into the atomics below
  std::vector<Destination> destinations;
  bool stopped = false;  // owner thread only
  std::atomic<std::uint64_t> frames_submitted{0}, frames_dropped{0}, frames_published{0},
      datagrams_sent{0}, datagrams_dropped{0}, send_errors{0}, encode_errors{0};
};

Publisher::Publisher(PublisherConfig config) : impl_(std::make_unique<Impl>(config.queue_capacity)) {
  impl_->destinations.reserve(config.destinations.size());
  for (auto& d : config.destinations) {
    const bool v6 = d.endpoint.family() == AF_INET6;
    UdpSocket& s = v6 ? impl_->v6 : impl_->v4;
    if (!s.valid()) s = UdpSocket::for_sending(d.endpoint.family());
    impl_->destinations.push_back(
        {d.endpoint, FrameEncoder(std::move(d.encoder)), v6 ? &impl_->v6_batch : &impl_->v4_batch});
  }
  // One offset for the publisher's lifetime, so time tags never jump when the wall clock is
  // adjusted mid-stream (they stay evenly spaced like the frames).
  steady_to_unix_ns_ = rt::unix_now_ns() - rt::steady_now_ns();
  thread_ = std::thread([this] { run(); });
}

Publisher::~Publisher() { stop(); }

bool Publisher::submit(const Frame& frame, std::int64_t present_steady_ns) noexcept {
  // try_push never allocates or blocks: the queue's slots were allocated at construction.
  if (!impl_->push(Item{frame, present_steady_ns, false})) {
    impl_->frames_dropped.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  impl_->frames_submitted.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void Publisher::stop() noexcept {
  if (impl_->stopped) return;
  impl_->stopped = true;
  // The producer has stopped, so the publisher thread only drains: room appears shortly.
  while (!impl_->push(Item{Frame{}, 0, true})) std::this_thread::yield();
  if (thread_.joinable()) thread_.join();
}

void Publisher::run() noexcept {
  Impl& m = *impl_;
  Impl::Sender sender;
  sender.impl = &m;
  Item item;
  // Frames queued together (many streams due at once) are encoded together and their
  // datagrams sent in batches, a system call per batch instead of per datagram; a batch goes
  // out as soon as the queue is empty, so no frame waits for a later one.
  constexpr int kFramesPerBatch = 64;
  for (;;) {
    m.pop_wait(item);
    int taken = 0;
    bool stop = false;
    for (;;) {
      if (item.stop) {
        stop = true;
        break;
      }
      std::int64_t present = item.present_steady_ns != 0 ? item.present_steady_ns : item.frame.emit_ns;
      if (present == 0) present = rt::steady_now_ns();
      const TimeTag tag = TimeTag::from_unix_ns(to_unix_ns(present));
      for (auto& d : m.destinations) {
        sender.dest = &d;
        if (d.encoder.encode(item.frame, tag, sender) < 0)
          m.encode_errors.fetch_add(1, std::memory_order_relaxed);
      }
      if (++taken == kFramesPerBatch || !m.queue.try_pop(item)) break;
    }
    m.send_batches();
    // Published once sent, so a reader that sees a frame counted sees its datagrams counted.
    m.frames_published.fetch_add(static_cast<std::uint64_t>(taken), std::memory_order_release);
    if (stop) return;
  }
}

PublisherStats Publisher::stats() const noexcept {
  const Impl& m = *impl_;
  auto r = [](const std::atomic<std::uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  // Braced initialisers are evaluated in order: frames_published (acquire) before the datagram
  // counts, which were stored before it.
  return {r(m.frames_submitted), r(m.frames_dropped), m.frames_published.load(std::memory_order_acquire),
          r(m.datagrams_sent), r(m.datagrams_dropped), r(m.send_errors), r(m.encode_errors)};
}

std::size_t Publisher::destinations() const noexcept { return impl_->destinations.size(); }

}  // namespace jali::net
