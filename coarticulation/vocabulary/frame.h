#pragma once
// One animation frame: what every sink and network profile receives.
#include <cstdint>

#include "media_time.h"
#include "viseme.h"

namespace jali {

struct Frame {
  std::uint64_t index = 0;     // k: the frame describes the face at t = k / fps
  std::uint32_t stream = 0;    // stream (voice / character) id
  // The stream's look-ahead L when the frame was released, in µs (it changes with a live
  // latency control); -1 = not stated (offline render, tests). Native OSC announces it.
  std::int32_t latency_us = -1;
  MediaTime t;                 // media time of the frame
  float ja = 0.0f;             // JALI jaw field value, 0..1
  float li = 0.0f;             // JALI lip field value, 0..1
  float jaw = 0.0f;            // jaw opening 0..1, from the visemes' jaw parts and JA
  VisemeWeights visemes{};     // 0..1, table order
  // Wall-clock instants (steady_clock nanoseconds; 0 = not measured, e.g. offline render).
  std::int64_t audio_arrival_ns = 0;  // when the audio up to t + look-ahead had arrived
  std::int64_t emit_ns = 0;           // when the engine produced the frame
  // When the sound at t was captured (live) or replayed (file), on the stream's clock: the
  // presentation time OSC bundles carry (docs/protocol.md, "Time tags").
  std::int64_t present_ns = 0;
};

}  // namespace jali
