#pragma once
// An animation channel as exporters see it: a name and sparse (time, value) keys. The offline
// render turns viseme curves and the JA/LI curves into these, so exporters (JSON, MEL) know
// nothing of how the keys were made.
#include <string>
#include <vector>

namespace jali {

struct ChannelKey {
  double t = 0.0;  // media time, seconds
  double value = 0.0;
  // Tangents (value per second) arriving at and leaving the key; the curve between two keys is
  // the cubic Hermite through them. 0/0 = a flat key (smoothstep to the next one).
  double slope_in = 0.0;
  double slope_out = 0.0;
};

struct KeyedChannel {
  std::string name;  // viseme name (table order) or "ja" / "li"
  std::vector<ChannelKey> keys;
};

}  // namespace jali
