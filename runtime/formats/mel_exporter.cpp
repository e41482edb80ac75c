#include "runtime/formats/mel_exporter.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace jali {

namespace {

bool is_identifier(const std::string& s, bool allow_path) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                    (allow_path && (c == ':' || c == '|'));
    if (!ok) return false;
  }
  return true;
}

// Maya's named time units (`currentUnit -time`); other rates fall back to "<fps>fps".
std::string maya_time_unit(double fps) {
  struct Unit { double fps; const char* name; };
  static constexpr Unit units[] = {{15, "game"}, {24, "film"}, {25, "pal"},  {30, "ntsc"},
                                   {48, "show"}, {50, "palf"}, {60, "ntscf"}};
  for (const auto& u : units)
    if (std::abs(u.fps - fps) < 1e-9) return u.name;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%gfps", fps);
  return buf;
}

}  // namespace

std::string channels_to_mel(std::span<const KeyedChannel> channels, const MelOptions& options) {
  if (!is_identifier(options.node, true))
    throw std::invalid_argument("MEL node name '" + options.node + "' is not a Maya identifier");
  if (!(options.fps > 0.0)) throw std::invalid_argument("MEL fps must be positive");

  std::string out;
  out += "// JALI viseme animation written by jali-rt. Source this script in Maya with the rig\n";
  out += "// node selected or present; every key is a sparse animator-editable key.\n";
  out += "currentUnit -time " + maya_time_unit(options.fps) + ";\n";
  char buf[256];
  for (const KeyedChannel& ch : channels) {
    const std::string attr = options.attribute_prefix + ch.name;
    if (!is_identifier(attr, false))
      throw std::invalid_argument("MEL attribute name '" + attr + "' is not a Maya identifier");
    out += "// " + ch.name + "\n";
    for (const ChannelKey& k : ch.keys) {
      // Flat keys (most of them: apexes, rests) keep flat tangents so Maya's curve holds and
      // eases exactly like ours; keys where two arcs cross get spline tangents (an approximation
      // of our exact slopes, which the JSON output carries).
      const char* in = k.slope_in == 0.0 ? "flat" : "spline";
      const char* out_type = k.slope_out == 0.0 ? "flat" : "spline";
      std::snprintf(buf, sizeof buf,
                    "setKeyframe -time %.4f -value %.6f -inTangentType %s -outTangentType %s "
                    "-attribute \"%s\" \"%s\";\n",
                    k.t * options.fps, k.value, in, out_type, attr.c_str(), options.node.c_str());
      out += buf;
    }
  }
  return out;
}

}  // namespace jali
