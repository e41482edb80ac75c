#pragma once
// A live meter on a terminal: the JA/LI field, the jaw and the strongest visemes of one stream
// (the first stream whose frames arrive), redrawn in place. What `jali stream --meter` shows
// while the README's sample plays.
//
// On a terminal (isatty) the two meter lines are redrawn at most `refresh_hz` times a second of
// wall time (ANSI cursor-up, so the rest of the screen is left alone). Anywhere else (a pipe, a
// log file, CI) one plain line is printed per `line_period_seconds` of media time, so the text
// is the same on every run. close() draws the last frame and one summary line.
//
// Threads: a FrameSink, so it runs on its own sink thread and may block on the terminal without
// delaying any frame of the engine.
#include <cstdint>
#include <cstdio>
#include <optional>

#include "runtime/sinks/frame_sink.h"
#include "runtime/sinks/meter_view.h"

namespace jali::sinks {

struct TerminalMeterOptions {
  double refresh_hz = 20.0;          // terminal redraws per wall second, at most
  double line_period_seconds = 0.5;  // not a terminal: one line per this much media time
  std::optional<bool> terminal;      // force terminal (true) or plain (false) mode; default: isatty
  MeterLayout layout;
};

class TerminalMeterSink final : public FrameSink {
 public:
  explicit TerminalMeterSink(std::FILE* out = stderr, TerminalMeterOptions options = {});

  void write(std::span<const Frame> frames) override;
  void close() override;

  std::uint64_t frames_seen() const noexcept { return frames_; }  // of the metered stream
  std::uint64_t draws() const noexcept { return draws_; }

 private:
  void draw(const Frame& frame);

  std::FILE* out_;
  TerminalMeterOptions options_;
  bool terminal_;
  std::optional<std::uint32_t> stream_;  // the metered stream
  std::uint32_t other_streams_ = 0;      // streams seen besides it
  Frame last_{};
  std::uint64_t frames_ = 0;
  std::uint64_t draws_ = 0;
  bool drawn_lines_ = false;  // terminal mode: two meter lines are on screen
  double next_line_t_ = 0.0;  // plain mode: media time of the next line
  std::int64_t next_draw_ns_ = 0;  // rt::steady_now_ns
  float peak_ja_ = 0.0f, peak_li_ = 0.0f;
  VisemeWeights peak_{};
};

}  // namespace jali::sinks
