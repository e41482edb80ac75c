#pragma once
// The publisher: the engine hands it frames from its worker thread; a publisher thread of its
// own encodes them (FrameEncoder, one per destination) and sends them with non-blocking UDP.
// The real-time threads never touch a socket.
//
//   engine worker --submit()--> [SPSC queue, capacity queue_capacity frames] --> publisher thread
//                  never blocks; full queue: the frame is dropped and counted (frames_dropped)
//
// Time tags: a frame's presentation time is given as a steady_clock instant (what the engine
// measures with); the publisher converts it to the wall clock (system_clock) with an offset
// measured once at construction, and writes it as the bundle's NTP time tag.
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "coarticulation/vocabulary/frame.h"
#include "net/frame_encoder.h"
#include "net/udp_socket.h"

namespace jali::net {

struct DestinationConfig {
  Endpoint endpoint;
  EncoderConfig encoder;
};

struct PublisherConfig {
  std::vector<DestinationConfig> destinations;
  std::size_t queue_capacity = 512;  // frames; ~8.5 s at 60 fps for one stream
};

struct PublisherStats {
  std::uint64_t frames_submitted = 0;   // accepted by submit()
  std::uint64_t frames_dropped = 0;     // submit() found the queue full
  std::uint64_t frames_published = 0;   // frames taken from the queue and encoded
  std::uint64_t datagrams_sent = 0;
  std::uint64_t datagrams_dropped = 0;  // the socket buffer was full (send would block)
  std::uint64_t send_errors = 0;        // other send failures (e.g. no route)
  std::uint64_t encode_errors = 0;      // a frame a destination's encoder could not encode
};

class Publisher {
 public:
  // Opens one socket per address family, builds the encoders, starts the thread.
  // Throws jali::InputError (bad map, socket failure).
  explicit Publisher(PublisherConfig config);
  ~Publisher();  // stop()
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // From ONE producer thread (the engine worker that owns the stream(s)): queues a frame.
  // present_steady_ns = steady_clock nanoseconds at which the frame should be shown; 0 = use
  // frame.emit_ns, or the time of sending when that is 0 too. Never blocks, never allocates.
  // Returns false when the queue is full (the frame is dropped and counted).
  bool submit(const Frame& frame, std::int64_t present_steady_ns = 0) noexcept;

  // Sends what is queued, then stops the thread. Blocks until it has. Call after the producer
  // has stopped submitting; idempotent.
  void stop() noexcept;

  // Any thread. Counters are read individually (relaxed): a consistent-enough snapshot.
  PublisherStats stats() const noexcept;
  std::size_t destinations() const noexcept;

  // steady_clock ns -> system_clock ns since the Unix epoch, as used for time tags.
  std::int64_t to_unix_ns(std::int64_t steady_ns) const noexcept { return steady_ns + steady_to_unix_ns_; }

 private:
  struct Impl;
  void run() noexcept;
  std::unique_ptr<Impl> impl_;
  std::int64_t steady_to_unix_ns_ = 0;
  std::thread thread_;
};

}  // namespace jali::net
