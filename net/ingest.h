#pragma once
// Inbound OSC: phoneme events and live controls (docs/protocol.md, "Ingest").
//
//   /jali/phoneme        ,isff[i[i[i]]]  stream, ARPAbet label ("AH1", "T", "sil"), start s, end s,
//                                        [stress -1|0|1|2, word index (-1 none), word flags]
//   /jali/phoneme/apple  same, with a Table 4 (Apple) symbol ("UX", "T", "%")
//   /jali/control/ja       ,if  stream, JA override 0..1 (negative: release the override)
//   /jali/control/li       ,if  stream, LI override 0..1 (negative: release)
//   /jali/control/latency  ,if  stream, look-ahead in ms, 0..2000
//   /jali/control/mute     ,ii  (or ,iT / ,iF) stream, 1 mute / 0 unmute
// Times may be f or d; integers i or h. Word flags: 1 first phoneme of its word, 2 last,
// 4 the word is a de-stressed function word. A stress 0..2 follows the rule JSON lines follow
// (coarticulation/stated_stress.h): "AH" with 1 is UX, a stress that contradicts the label's
// digit or is not 0 on a consonant or pause makes the message a bad value.
//
// decode_ingest() is pure (no I/O, no clock): bytes in, events out to a sink, counters moved.
// It may allocate on its very first call (notation tables are parsed once on first use) and
// never after; it runs on the listener thread, not on a real-time one.
#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <string_view>

#include "coarticulation/vocabulary/phoneme.h"

namespace jali::net {

struct IngestPhoneme {
  std::uint32_t stream = 0;
  PhonemeEvent event;  // phoneme, stress, start, end, word fields; decoded from the label
};

enum class ControlKind : std::uint8_t { JawOverride, LipOverride, LatencyMs, Mute };

struct IngestControl {
  std::uint32_t stream = 0;
  ControlKind kind = ControlKind::JawOverride;
  float value = 0.0f;    // JA/LI 0..1, latency ms, mute 0/1
  bool release = false;  // JA/LI: the override is released (value is 0)
};

// Receives decoded input; called on the thread that decodes (the listener thread).
class IngestSink {
 public:
  virtual ~IngestSink() = default;
  virtual void on_phoneme(const IngestPhoneme& p) noexcept = 0;
  virtual void on_control(const IngestControl& c) noexcept = 0;
};

// What happened to the input; one decoder thread writes, any thread reads.
struct IngestCounters {
  std::atomic<std::uint64_t> packets{0};          // datagrams received
  std::atomic<std::uint64_t> malformed{0};        // packets that are not valid OSC (dropped whole)
  std::atomic<std::uint64_t> oversized{0};        // packets larger than the receive limit (dropped)
  std::atomic<std::uint64_t> unknown_address{0};  // messages to an address we do not serve
  std::atomic<std::uint64_t> bad_arguments{0};    // wrong type tags or count for the address
  std::atomic<std::uint64_t> bad_values{0};       // right types, value out of range / unknown phoneme
  std::atomic<std::uint64_t> phonemes{0};         // phoneme events delivered
  std::atomic<std::uint64_t> controls{0};         // controls delivered
};

// Decodes one datagram; delivers every valid message to sink, counts the rest.
void decode_ingest(std::span<const std::byte> packet, IngestSink& sink, IngestCounters& counters) noexcept;

}  // namespace jali::net
