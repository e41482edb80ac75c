#pragma once
// The phoneme ingest edge of one stream: a bounded lock-free queue of phoneme events
// (moodycamel::ConcurrentQueue, so several ingest sources - stdin, OSC, a recognizer - may feed
// one stream; events of each producer stay in order).
//
// Threads, bound and drops: BoundedQueue (bounded_queue.h).
#include <cstdint>

#include "coarticulation/vocabulary/phoneme.h"
#include "runtime/engine/bounded_queue.h"

namespace jali::engine {

// A phoneme event and when the stream may use it. `release_sample` = 0: as soon as it arrives
// (live ingest). Otherwise the worker hands it to the pipeline just before audio sample
// `release_sample` (file replay simulating an aligner: end time + aligner lag), which makes
// replay deterministic whatever the thread timing.
// `kind`: a final event, or a tentative one (VoicePipeline::push_tentative): TentativeFirst
// starts a new tentative set.
enum class PhonemeKind : std::uint8_t { Final, TentativeFirst, Tentative };

struct TimedPhoneme {
  PhonemeEvent event;
  std::uint64_t release_sample = 0;
  PhonemeKind kind = PhonemeKind::Final;
};

using PhonemeQueue = BoundedQueue<TimedPhoneme>;

}  // namespace jali::engine
