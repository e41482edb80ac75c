#include "net/destinations.h"

#include "coarticulation/vocabulary/input_error.h"

namespace jali::net {

std::string profile_names() {
  std::string s;
  for (const auto& p : profiles()) {
    if (!s.empty()) s += ", ";
    s += p.name;
  }
  return s;
}

std::vector<DestinationConfig> destinations_from_options(const std::vector<std::string>& osc,
                                                         const std::vector<std::string>& profile,
                                                         const std::vector<std::string>& map,
                                                         const EncoderConfig& common) {
  // A profile or map belongs to a destination: without one it would silently do nothing.
  if (osc.empty() && (!profile.empty() || !map.empty()))
    throw InputError(std::string(profile.empty() ? "--map '" + map.front() : "--profile '" + profile.front()) +
                     "' given without --osc: each applies to the --osc HOST:PORT destination in the same place");
  if (profile.size() > osc.size())
    throw InputError("--profile given " + std::to_string(profile.size()) + " times for " +
                     std::to_string(osc.size()) + " --osc destinations (expected at most one each)");
  if (map.size() > osc.size())
    throw InputError("--map given " + std::to_string(map.size()) + " times for " +
                     std::to_string(osc.size()) + " --osc destinations (expected at most one each)");
  std::vector<DestinationConfig> out;
  const ProfileSpec* last = &native_profile();
  for (std::size_t k = 0; k < osc.size(); ++k) {
    if (k < profile.size()) {
      last = find_profile(profile[k]);
      if (last == nullptr)
        throw InputError("--profile '" + profile[k] + "': expected one of " + profile_names());
    }
    DestinationConfig d;
    d.endpoint = parse_endpoint(osc[k], last->default_port, "--osc");
    d.encoder = common;
    d.encoder.profile = last;
    d.encoder.map.reset();
    if (k < map.size() && map[k] != "-") {
      if (last->transport == Transport::Native)
        throw InputError("--map '" + map[k] + "': the native profile takes no map (it sends JALI visemes as they are)");
      d.encoder.map = RetargetMap::load(map[k]);
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace jali::net
