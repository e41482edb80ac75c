#pragma once
// A progress line on stderr for long offline work (`jali render`: recognition, alignment,
// rendering): "jali render: recognizing words  42 %  0:03", redrawn in place with '\r' while a
// stage runs (a ticker thread updates the elapsed time every 250 ms, so a stage that is one
// long library call still shows it is alive), erased when the work is done or on the way out of
// an error. Only when stderr is a terminal: a pipe or a file gets nothing.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "coarticulation/vocabulary/progress.h"

namespace jali::cli {

class ProgressLine {
 public:
  // prefix: what the line starts with ("jali render"). Shown iff isatty(stderr).
  explicit ProgressLine(std::string prefix);
  ~ProgressLine();  // erases the line
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool shown() const noexcept { return enabled_; }
  // A stage started or advanced; fraction 0..1, negative when unknown. Any thread.
  void update(std::string_view stage, double fraction);
  // Erases the line (before other output on stderr); the next update() draws it again.
  void clear();
  // update() as a library callback.
  ProgressCallback callback();

 private:
  void draw_locked();
  void erase_locked();
  void tick();

  std::string prefix_;
  bool enabled_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string stage_;
  double fraction_ = -1.0;
  bool visible_ = false;
  bool stopping_ = false;
  std::size_t drawn_width_ = 0;
  std::chrono::steady_clock::time_point stage_start_;
  std::thread ticker_;
};

}  // namespace jali::cli
