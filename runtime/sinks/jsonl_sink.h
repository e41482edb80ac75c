#pragma once
// Frames as JSON lines, all streams in one file, one object per frame:
//   {"stream":0,"frame":12,"t":0.200000,"ja":0.41,"li":0.5,"jaw":0.3,
//    "visemes":{"Ah":0.0,...},"audio_arrival_ns":...,"emit_ns":...,"present_ns":...}
// Viseme keys in table order; the three instants are Frame's (steady_clock ns, 0 = none):
// present_ns is the one an OSC bundle's time tag is made from. Committed atomically at close
// ("-" writes to stdout, unstaged). Fields: docs/engine.md, "Sinks".
#include <memory>
#include <string>

#include "runtime/sinks/frame_sink.h"
#include "runtime/formats/staged_file.h"

namespace jali::sinks {

class JsonLinesSink final : public FrameSink {
 public:
  explicit JsonLinesSink(const std::string& path);  // control thread; throws InputError

  void write(std::span<const Frame> frames) override;
  void close() override;

 private:
  std::unique_ptr<StagedFile> file_;  // null: stdout
  std::string text_;                  // sink-thread scratch
};

// One frame as a JSON object (no trailing newline), as JsonLinesSink writes it.
void append_frame_json(std::string& out, const Frame& frame);

}  // namespace jali::sinks
