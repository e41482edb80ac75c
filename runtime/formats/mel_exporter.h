#pragma once
// A Maya MEL script that keys a JALI rig, as the paper's pipeline outputs (§4, §5): one
// `setKeyframe` per sparse key (flat tangents where our key is flat, spline elsewhere), times
// in frames of the scene's time unit.
#include <span>
#include <string>

#include "runtime/pipeline/keyed_channel.h"

namespace jali {

struct MelOptions {
  std::string node = "JALI_rig";   // the rig node whose attributes are keyed
  std::string attribute_prefix;    // prepended to each channel name, e.g. "jali_"
  double fps = 60.0;               // scene time unit; Maya's named units are used when it has one
};

// Throws std::invalid_argument if the node or a resulting attribute name is not a valid
// Maya identifier (letters, digits, underscore; node names may hold ':' and '|').
std::string channels_to_mel(std::span<const KeyedChannel> channels, const MelOptions& options);

}  // namespace jali
