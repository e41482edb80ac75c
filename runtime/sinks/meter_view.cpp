#include "runtime/sinks/meter_view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace jali::sinks {

namespace {

void append_bar(std::string& out, float value, int width) {
  const float v = std::isfinite(value) ? std::clamp(value, 0.0f, 1.0f) : 0.0f;
  const int filled = static_cast<int>(std::lround(v * static_cast<float>(width)));
  out.append(static_cast<std::size_t>(filled), '#');
  out.append(static_cast<std::size_t>(width - filled), '-');
}

void append_value(std::string& out, float value) {
  char buf[16];
  std::snprintf(buf, sizeof buf, " %4.2f", std::isfinite(value) ? value : 0.0f);
  out += buf;
}

// Viseme indices, strongest first; ties keep table order so the display does not flicker.
std::array<int, kVisemeCount> ranked(const VisemeWeights& w) {
  std::array<int, kVisemeCount> order{};
  for (int v = 0; v < kVisemeCount; ++v) order[static_cast<std::size_t>(v)] = v;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return w[static_cast<std::size_t>(a)] > w[static_cast<std::size_t>(b)];
  });
  return order;
}

}  // namespace

MeterLines render_meter(const Frame& frame, const MeterLayout& layout) {
  MeterLines lines;
  char head[64];
  std::snprintf(head, sizeof head, "t %8.3f s  frame %6llu ", frame.t.seconds,
                static_cast<unsigned long long>(frame.index));
  lines.fields = head;
  const std::array<std::pair<const char*, float>, 3> fields{{{"  JA ", frame.ja}, {"  LI ", frame.li}, {"  jaw ", frame.jaw}}};
  for (const auto& [name, value] : fields) {
    lines.fields += name;
    append_bar(lines.fields, value, layout.bar_width);
    append_value(lines.fields, value);
  }

  const auto order = ranked(frame.visemes);
  const int shown = std::clamp(layout.visemes, 0, kVisemeCount);
  for (int i = 0; i < shown; ++i) {
    if (i > 0) lines.visemes += "  ";
    const int v = order[static_cast<std::size_t>(i)];
    const float w = frame.visemes[static_cast<std::size_t>(v)];
    char name[16];
    if (w >= layout.floor) {
      std::snprintf(name, sizeof name, "%-7s", std::string(kVisemeNames[static_cast<std::size_t>(v)]).c_str());
      lines.visemes += name;
      append_bar(lines.visemes, w, layout.bar_width);
      append_value(lines.visemes, w);
    } else {
      // Keep the width constant: an inactive slot is blank.
      lines.visemes.append(7 + static_cast<std::size_t>(layout.bar_width) + 5, ' ');
    }
  }
  return lines;
}

std::string render_meter_line(const Frame& frame, const MeterLayout& layout) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "t=%.3f JA %.2f LI %.2f jaw %.2f |", frame.t.seconds, frame.ja, frame.li,
                frame.jaw);
  std::string line = buf;
  const auto order = ranked(frame.visemes);
  bool any = false;
  for (int i = 0; i < std::clamp(layout.visemes, 0, kVisemeCount); ++i) {
    const int v = order[static_cast<std::size_t>(i)];
    const float w = frame.visemes[static_cast<std::size_t>(v)];
    if (!(w >= layout.floor)) break;
    std::snprintf(buf, sizeof buf, " %s %.2f", std::string(kVisemeNames[static_cast<std::size_t>(v)]).c_str(), w);
    line += buf;
    any = true;
  }
  if (!any) line += " (rest)";
  return line;
}

}  // namespace jali::sinks
