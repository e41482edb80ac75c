#pragma once
// Publisher destinations from the command line's repeatable options (`jali stream`, `jali live`,
// `jali say`): --osc HOST:PORT (repeatable, IPv4, IPv6 as [addr]:port, or a name),
// --profile NAME (one per destination, in the same order; a missing one repeats the last given,
// native when none is), --map FILE (one per destination, same order; "-" or a missing one keeps
// the profile's shipped map). A HOST without :PORT gets the profile's default port. A --profile
// or --map without any --osc is an error (it would do nothing).
// Throws jali::InputError with the option and value at fault. Configuration time only.
#include <string>
#include <vector>

#include "net/frame_encoder.h"
#include "net/udp_socket.h"

namespace jali::net {

// Where one stream of frames goes, and how it is encoded there.
struct DestinationConfig {
  Endpoint endpoint;
  EncoderConfig encoder;
};

std::vector<DestinationConfig> destinations_from_options(const std::vector<std::string>& osc,
                                                         const std::vector<std::string>& profile,
                                                         const std::vector<std::string>& map,
                                                         const EncoderConfig& common = {});

// "native, vmc, vmc1, arkit, arkit-osc, oculus, oculus-osc" (for --help texts).
std::string profile_names();

}  // namespace jali::net
