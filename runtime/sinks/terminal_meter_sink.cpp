#include "runtime/sinks/terminal_meter_sink.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "runtime/rt/wall_clock.h"

namespace jali::sinks {

TerminalMeterSink::TerminalMeterSink(std::FILE* out, TerminalMeterOptions options)
    : out_(out), options_(options) {
  terminal_ = options_.terminal.value_or(out_ != nullptr && ::isatty(::fileno(out_)) == 1);
}

void TerminalMeterSink::write(std::span<const Frame> frames) {
  for (const Frame& f : frames) {
    if (!stream_) stream_ = f.stream;
    if (f.stream != *stream_) {
      // Every stream starts at frame 0, once: that counts the streams not shown.
      if (f.index == 0) ++other_streams_;
      continue;
    }
    last_ = f;
    ++frames_;
    peak_ja_ = std::max(peak_ja_, f.ja);
    peak_li_ = std::max(peak_li_, f.li);
    for (std::size_t v = 0; v < peak_.size(); ++v) peak_[v] = std::max(peak_[v], f.visemes[v]);

    if (terminal_) {
      const std::int64_t now = rt::steady_now_ns();
      if (now < next_draw_ns_) continue;
      next_draw_ns_ = now + static_cast<std::int64_t>(1e9 / std::max(options_.refresh_hz, 0.1));
      draw(f);
    } else if (f.t.seconds + 1e-9 >= next_line_t_) {
      next_line_t_ = (std::floor(f.t.seconds / options_.line_period_seconds + 1e-9) + 1.0) *
                     options_.line_period_seconds;
      draw(f);
    }
  }
  if (terminal_) std::fflush(out_);
}

void TerminalMeterSink::draw(const Frame& frame) {
  ++draws_;
  if (!terminal_) {
    std::fprintf(out_, "meter: %s\n", render_meter_line(frame, options_.layout).c_str());
    return;
  }
  const MeterLines lines = render_meter(frame, options_.layout);
  // Back to the first meter line, then overwrite both lines, clearing what is right of them.
  if (drawn_lines_) std::fputs("\x1b[2A\r", out_);
  std::fprintf(out_, "%s\x1b[K\n%s\x1b[K\n", lines.fields.c_str(), lines.visemes.c_str());
  drawn_lines_ = true;
}

void TerminalMeterSink::close() {
  if (out_ == nullptr) return;
  if (frames_ > 0 && terminal_) draw(last_);
  if (!stream_) {
    std::fprintf(out_, "meter: no frames\n");
    std::fflush(out_);
    return;
  }
  // The three visemes that opened widest over the whole stream.
  std::array<int, kVisemeCount> order{};
  for (int v = 0; v < kVisemeCount; ++v) order[static_cast<std::size_t>(v)] = v;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return peak_[static_cast<std::size_t>(a)] > peak_[static_cast<std::size_t>(b)];
  });
  std::string peaks;
  for (int i = 0; i < 3; ++i) {
    const auto v = static_cast<std::size_t>(order[static_cast<std::size_t>(i)]);
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s%s %.2f", i ? ", " : "", std::string(kVisemeNames[v]).c_str(), peak_[v]);
    peaks += buf;
  }
  std::fprintf(out_, "meter: stream %u, %llu frames to t=%.3f s; peak JA %.2f, LI %.2f; widest visemes %s%s\n",
               *stream_, static_cast<unsigned long long>(frames_), last_.t.seconds, peak_ja_, peak_li_,
               peaks.c_str(),
               other_streams_ ? (" (" + std::to_string(other_streams_) + " more streams not shown)").c_str() : "");
  std::fflush(out_);
}

}  // namespace jali::sinks
