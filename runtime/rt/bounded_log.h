#pragma once
// A fixed-capacity record of events, written by one thread and read after it is joined: the
// real-time threads' trace (worker passes, feeder ticks, deadline misses). All memory is taken
// and written once at construction (so no page is first touched, and faulted in, by a push);
// push() never allocates, locks or blocks. A full log keeps the first `capacity` events and
// counts the rest, so what is kept is a prefix, never a sample.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace jali::rt {

template <class Event>
class BoundedLog {
 public:
  BoundedLog() = default;
  // Control thread. 0: a log that keeps nothing (every push is counted as over).
  explicit BoundedLog(std::size_t capacity) {
    events_.resize(capacity);  // writes every page here, on the control thread
    events_.clear();           // keeps the capacity
  }

  // Writer thread. False: the log is full; the event was counted, not kept.
  bool push(const Event& e) noexcept {
    if (events_.size() == events_.capacity()) {
      ++over_;
      return false;
    }
    events_.push_back(e);  // within the reserved capacity: no allocation
    return true;
  }

  bool enabled() const noexcept { return events_.capacity() > 0; }
  // After the writer is joined.
  std::span<const Event> events() const noexcept { return events_; }
  std::uint64_t over() const noexcept { return over_; }  // events pushed when full

 private:
  std::vector<Event> events_;
  std::uint64_t over_ = 0;
};

}  // namespace jali::rt
