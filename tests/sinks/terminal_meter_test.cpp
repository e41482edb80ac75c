// The live terminal meter (runtime/sinks/terminal_meter_sink.h, meter_view.h): what it draws,
// how often, and that odd frames (NaN, out of range) cannot break its layout.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "runtime/sinks/meter_view.h"
#include "runtime/sinks/terminal_meter_sink.h"

using namespace jali;
using namespace jali::sinks;

namespace {

Frame frame_at(std::uint64_t k, double fps, std::uint32_t stream = 0) {
  Frame f;
  f.index = k;
  f.stream = stream;
  f.t = MediaTime{static_cast<double>(k) / fps};
  f.ja = 0.25f;
  f.li = 0.75f;
  f.jaw = 0.5f;
  return f;
}

std::string read_all(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  return text;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

}  // namespace

TEST_CASE("meter view: bars for JA/LI/jaw and the strongest visemes, strongest first", "[meter]") {
  Frame f = frame_at(74, 60.0);
  f.visemes[static_cast<std::size_t>(Viseme::MBP)] = 1.0f;
  f.visemes[static_cast<std::size_t>(Viseme::Ah)] = 0.5f;
  MeterLayout layout;
  layout.bar_width = 10;
  const MeterLines lines = render_meter(f, layout);
  INFO(lines.fields << "\n" << lines.visemes);
  CHECK(lines.fields.find("frame     74") != std::string::npos);
  CHECK(lines.fields.find("JA ###------- 0.25") != std::string::npos);  // 2.5 rounds to 3
  CHECK(lines.fields.find("LI ########-- 0.75") != std::string::npos);
  CHECK(lines.fields.find("jaw #####----- 0.50") != std::string::npos);
  CHECK(lines.visemes.find("MBP    ########## 1.00  Ah     #####----- 0.50") == 0);

  // The width never depends on the values, so a redraw in place leaves nothing stale.
  Frame rest = frame_at(1, 60.0);
  Frame odd = frame_at(123456, 60.0);
  odd.ja = std::numeric_limits<float>::quiet_NaN();
  odd.li = 7.0f;
  odd.visemes[3] = -2.0f;
  odd.visemes[4] = std::numeric_limits<float>::infinity();
  for (const Frame& g : {rest, odd}) {
    const MeterLines other = render_meter(g, layout);
    CHECK(other.fields.size() == lines.fields.size());
    CHECK(other.visemes.size() == lines.visemes.size());
  }
  CHECK(render_meter_line(f) == "t=1.233 JA 0.25 LI 0.75 jaw 0.50 | MBP 1.00 Ah 0.50");
  CHECK(render_meter_line(rest) == "t=0.017 JA 0.25 LI 0.75 jaw 0.50 | (rest)");
}

TEST_CASE("meter sink, not a terminal: one line per half second of media time, then a summary", "[meter]") {
  std::FILE* out = std::tmpfile();
  REQUIRE(out != nullptr);
  TerminalMeterOptions options;
  options.terminal = false;
  TerminalMeterSink sink(out, options);
  std::vector<Frame> frames;
  for (std::uint64_t k = 0; k < 120; ++k) {  // 2 s at 60 fps, two streams interleaved
    frames.push_back(frame_at(k, 60.0, 0));
    frames.push_back(frame_at(k, 60.0, 1));
  }
  frames[60].visemes[static_cast<std::size_t>(Viseme::FV)] = 0.8f;  // stream 0, frame 30
  sink.write(std::span<const Frame>(frames).first(100));
  sink.write(std::span<const Frame>(frames).subspan(100));
  sink.close();
  const std::string text = read_all(out);
  std::fclose(out);
  INFO(text);
  CHECK(sink.frames_seen() == 120);
  CHECK(count(text, "meter: t=") == 4);  // t = 0, 0.5, 1.0, 1.5
  CHECK(text.find("meter: t=0.500 JA 0.25 LI 0.75 jaw 0.50 | FV 0.80") != std::string::npos);
  CHECK(text.find("\x1b[") == std::string::npos);  // no escape codes in a log
  CHECK(text.find("meter: stream 0, 120 frames to t=1.983 s; peak JA 0.25, LI 0.75; widest visemes FV 0.80") !=
        std::string::npos);
  CHECK(text.find("(1 more streams not shown)") != std::string::npos);
}

TEST_CASE("meter sink, terminal: redraws two lines in place, throttled to the refresh rate", "[meter]") {
  std::FILE* out = std::tmpfile();
  REQUIRE(out != nullptr);
  TerminalMeterOptions options;
  options.terminal = true;
  options.refresh_hz = 0.5;  // at most one redraw per 2 s of wall time: the test takes less
  TerminalMeterSink sink(out, options);
  std::vector<Frame> frames;
  for (std::uint64_t k = 0; k < 600; ++k) frames.push_back(frame_at(k, 60.0));
  for (std::size_t i = 0; i < frames.size(); i += 7)
    sink.write(std::span<const Frame>(frames).subspan(i, std::min<std::size_t>(7, frames.size() - i)));
  sink.close();
  const std::string text = read_all(out);
  std::fclose(out);
  CHECK(sink.draws() == 2);                 // the first frame, and the last one at close
  CHECK(count(text, "\x1b[2A\r") == 1);     // the second draw went back up over the first
  CHECK(count(text, "\x1b[K\n") == 4);
  CHECK(text.find("frame    599") != std::string::npos);
  CHECK(text.find("meter: stream 0, 600 frames") != std::string::npos);
}

TEST_CASE("meter sink with no frames says so", "[meter]") {
  std::FILE* out = std::tmpfile();
  REQUIRE(out != nullptr);
  TerminalMeterSink sink(out, {});
  sink.close();
  CHECK(read_all(out) == "meter: no frames\n");
  std::fclose(out);
}
