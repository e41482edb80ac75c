#include "tools/progress_line.h"

#include <unistd.h>

#include <cmath>

namespace jali::cli {

ProgressLine::ProgressLine(std::string prefix)
    : prefix_(std::move(prefix)), enabled_(::isatty(STDERR_FILENO) == 1) {
  if (enabled_) ticker_ = std::thread([this] { tick(); });
}

ProgressLine::~ProgressLine() {
  if (!enabled_) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    erase_locked();
  }
  wake_.notify_all();
  ticker_.join();
}

void ProgressLine::update(std::string_view stage, double fraction) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (stage != stage_) {
    stage_ = stage;
    stage_start_ = std::chrono::steady_clock::now();
  }
  fraction_ = fraction;
  draw_locked();
}

void ProgressLine::clear() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  erase_locked();
  stage_.clear();
}

ProgressCallback ProgressLine::callback() {
  return [this](std::string_view stage, double fraction) { update(stage, fraction); };
}

void ProgressLine::draw_locked() {
  if (stage_.empty()) return;
  const auto elapsed =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::steady_clock::now() - stage_start_);
  const long s = static_cast<long>(elapsed.count());
  std::string line = prefix_ + ": " + stage_;
  char tail[48];
  if (fraction_ >= 0.0)
    std::snprintf(tail, sizeof tail, "  %3d %%  %ld:%02ld",
                  static_cast<int>(std::floor(std::min(fraction_, 1.0) * 100.0)), s / 60, s % 60);
  else
    std::snprintf(tail, sizeof tail, "  %ld:%02ld", s / 60, s % 60);
  line += tail;
  // Spaces over what is left of a longer previous line.
  const std::size_t width = line.size();
  if (drawn_width_ > width) line.append(drawn_width_ - width, ' ');
  std::fprintf(stderr, "\r%s", line.c_str());
  std::fflush(stderr);
  drawn_width_ = width;
  visible_ = true;
}

void ProgressLine::erase_locked() {
  if (!visible_) return;
  std::fprintf(stderr, "\r%s\r", std::string(drawn_width_, ' ').c_str());
  std::fflush(stderr);
  visible_ = false;
  drawn_width_ = 0;
}

void ProgressLine::tick() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, std::chrono::milliseconds(250));
    if (!stopping_ && visible_) draw_locked();
  }
}

}  // namespace jali::cli
