#pragma once
// FrameSink: where finished frames go (a CSV or JSON-lines file, memory, a network publisher).
//
// Threads: a sink never runs on an engine worker. Each sink has its own thread (SinkRunner),
// fed by one bounded SPSC frame queue per worker; the worker only does try_enqueue and, when a
// queue is full, drops the frame and counts it. So a sink may block (file I/O, a slow socket)
// without ever delaying a frame of any stream; a stalled sink costs its own frames, nothing else.
#include <span>

#include "coarticulation/vocabulary/frame.h"

namespace jali::sinks {

class FrameSink {
 public:
  virtual ~FrameSink() = default;

  // Sink thread. Frames of each stream arrive in order (streams interleave). May block and
  // allocate. An exception is caught by the runner, reported (SinkRunner::error()) and ends
  // the sink: later frames are discarded and counted.
  virtual void write(std::span<const Frame> frames) = 0;

  // Sink thread, once, after the last write (also after an error): flush, commit files.
  // May throw (e.g. the output file cannot be renamed into place); reported like write().
  virtual void close() = 0;
};

}  // namespace jali::sinks
