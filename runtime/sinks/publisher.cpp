#include "runtime/sinks/publisher.h"

#include "runtime/rt/spsc_ring.h"

namespace jali::sinks {

namespace {
struct Item {
  Frame frame;
  std::int64_t present_steady_ns = 0;
  bool stop = false;  // sentinel: the thread drains up to here and exits
};
}  // namespace

struct Publisher::Impl {
  explicit Impl(PublisherConfig config)
      : queue(config.queue_capacity), sender(SenderConfig{std::move(config.destinations), config.observer}) {}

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
  FrameSender sender;  // the publisher thread's
  bool stopped = false;  // owner thread only
  std::atomic<std::uint64_t> frames_submitted{0}, frames_dropped{0};
};

Publisher::Publisher(PublisherConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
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
  Item item;
  for (;;) {
    m.pop_wait(item);
    std::size_t taken = 0;
    bool stop = false;
    for (;;) {
      if (item.stop) {
        stop = true;
        break;
      }
      m.sender.add(item.frame, item.present_steady_ns);
      if (++taken == FrameSender::kMaxPending || !m.queue.try_pop(item)) break;
    }
    m.sender.flush();
    if (stop) return;
  }
}

PublisherStats Publisher::stats() const noexcept {
  PublisherStats s = impl_->sender.stats();
  s.frames_submitted = impl_->frames_submitted.load(std::memory_order_relaxed);
  s.frames_dropped = impl_->frames_dropped.load(std::memory_order_relaxed);
  return s;
}

std::size_t Publisher::destinations() const noexcept { return impl_->sender.destinations(); }

std::int64_t Publisher::to_unix_ns(std::int64_t steady_ns) const noexcept { return impl_->sender.to_unix_ns(steady_ns); }

}  // namespace jali::sinks
