#pragma once
// The live-control edge of one stream: a bounded lock-free queue of StreamControls
// (moodycamel::ConcurrentQueue: any number of control threads - OSC ingest, a UI, a test - may
// send to one stream; each sender's controls stay in order).
//
// Threads, bound and drops: BoundedQueue (bounded_queue.h).
#include "runtime/engine/bounded_queue.h"
#include "runtime/engine/stream_control.h"

namespace jali::engine {

using ControlQueue = BoundedQueue<StreamControl>;

}  // namespace jali::engine
