#include "runtime/formats/csv_exporter.h"

#include <cstdio>

namespace jali {

namespace {
void append_number(std::string& out, double v, const char* format) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, format, v);
  out.append(buf, static_cast<std::size_t>(n));
}

std::string frames_to_table(std::span<const Frame> frames, char separator) {
  std::string out;
  for (const char* column : {"t", "ja", "li", "jaw"}) {
    if (!out.empty()) out += separator;
    out += column;
  }
  for (auto name : kVisemeNames) {
    out += separator;
    out += name;
  }
  out += '\n';
  out.reserve(out.size() + frames.size() * (8 * (kVisemeCount + 4)));
  for (const Frame& f : frames) {
    // Time with 6 decimals (µs); weights with 6 decimals: the equivalence tests compare at 1e-6.
    append_number(out, f.t.seconds, "%.6f");
    for (float v : {f.ja, f.li, f.jaw}) {
      out += separator;
      append_number(out, v, "%.6f");
    }
    for (float w : f.visemes) {
      out += separator;
      append_number(out, w, "%.6f");
    }
    out += '\n';
  }
  return out;
}

}  // namespace

std::string frames_to_csv(std::span<const Frame> frames) { return frames_to_table(frames, ','); }

std::string frames_to_tsv(std::span<const Frame> frames) { return frames_to_table(frames, '\t'); }

}  // namespace jali
