#pragma once
// The text of the live terminal meter for one frame: JA, LI and jaw as bars, then the
// strongest visemes of the frame as bars, strongest first. Pure: a frame in, lines out; the
// TerminalMeterSink decides when and where to draw them.
//
//   t   1.234 s  frame   74   JA ########---- 0.62  LI ######------ 0.51  jaw ####-------- 0.30
//   MBP    ############ 1.00  Ah     ######------ 0.48  LNTD   #----------- 0.09  -
#include <string>

#include "coarticulation/vocabulary/frame.h"

namespace jali::sinks {

struct MeterLayout {
  int bar_width = 12;    // characters per bar
  int visemes = 4;       // strongest visemes shown
  float floor = 0.005f;  // weights below this are not "active" (shown as "-")
};

// Two lines (each without a trailing newline), the same width for every frame so that a
// redraw in place leaves no stale characters.
struct MeterLines {
  std::string fields;   // time, frame index, JA, LI, jaw
  std::string visemes;  // the strongest visemes
};

MeterLines render_meter(const Frame& frame, const MeterLayout& layout = {});

// One line for logs and pipes: "t=1.234 JA 0.62 LI 0.51 jaw 0.30 | MBP 1.00 Ah 0.48".
std::string render_meter_line(const Frame& frame, const MeterLayout& layout = {});

}  // namespace jali::sinks
