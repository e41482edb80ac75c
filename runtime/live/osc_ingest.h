#pragma once
// OSC ingest into a running engine (docs/protocol.md, "Ingest"; docs/engine.md, "Live controls").
//
//   OSC sender --UDP--> listener thread: decode_ingest (net/ingest.h)
//        phoneme for stream S --> engine.input(S).push_phoneme (released on arrival)
//        control for stream S --> engine.input(S).push_control --> S's worker, between frames
//
// The listener thread is the ingest thread: it hands every decoded event straight to the
// stream's own bounded queues (StreamConfig::phoneme_capacity / control_capacity); a full queue
// drops the event and counts it here (dropped), an id with no stream counts unknown_stream.
// Nothing here touches a real-time thread: the worker only pops.
//
// Threads: construct, start(), stop() on the control thread; stats() and description() from
// any thread. Construct it after the engine's last add_stream(); the engine must outlive this
// object (or its stop()).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "runtime/engine/engine.h"

namespace jali::engine {

struct OscIngestConfig {
  std::string listen = "127.0.0.1:39571";  // HOST:PORT ([v6]:port); loopback unless told otherwise
  // Datagrams the kernel buffers for the listener while its thread is not running (socket
  // receive buffer = queue_capacity × 4096 bytes): a burst of this many packets survives a
  // listener that was descheduled. Decoded events then go straight to the streams' queues.
  std::size_t queue_capacity = 1024;
};

struct OscIngestStats {
  // From the listener and decoder (net::IngestCounters).
  std::uint64_t packets = 0;          // datagrams received
  std::uint64_t malformed = 0;        // not valid OSC: dropped whole
  std::uint64_t oversized = 0;        // larger than 4096 bytes: dropped
  std::uint64_t unknown_address = 0;  // messages to an address we do not serve
  std::uint64_t bad_arguments = 0;    // wrong type tags or count for the address
  std::uint64_t bad_values = 0;       // out of range, unknown phoneme
  // Handing over to the engine.
  std::uint64_t phonemes = 0;         // phoneme events queued into their stream
  std::uint64_t controls = 0;         // controls queued into their stream
  std::uint64_t unknown_stream = 0;   // valid message for a stream id the engine does not have
  std::uint64_t dropped = 0;          // the stream's queue was full
};

class OscIngest {
 public:
  // Binds the socket (nothing is received before start()). Throws jali::InputError naming the
  // address when it cannot be parsed or bound, std::invalid_argument for queue_capacity 0.
  OscIngest(const OscIngestConfig& config, Engine& engine);
  ~OscIngest();  // stop()
  OscIngest(const OscIngest&) = delete;
  OscIngest& operator=(const OscIngest&) = delete;

  // Starts the listener thread. Throws std::logic_error if called twice.
  void start();
  // Joins the listener thread (at most ~50 ms). Idempotent.
  void stop() noexcept;

  // "OSC ingest on 127.0.0.1:39571" (the bound address: the real port when 0 was asked for).
  std::string description() const;
  OscIngestStats stats() const;
  // The bound port (useful when the configuration asked for port 0).
  std::uint16_t port() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jali::engine
