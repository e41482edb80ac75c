#pragma once
// For the tests that send or receive frames over OSC: generated frames, free loopback ports.
#include <cmath>
#include <cstdint>

#include "coarticulation/vocabulary/frame.h"
#include "net/osc_listener.h"
#include "net/udp_socket.h"

namespace jali::test {

// Frame k of a generated stream: every field differs from frame to frame and stays in 0..1.
inline Frame make_frame(std::uint64_t k, std::uint32_t stream = 0, double fps = 60.0) {
  Frame f;
  f.index = k;
  f.stream = stream;
  f.t = MediaTime{static_cast<double>(k) / fps};
  f.ja = static_cast<float>(0.5 + 0.4 * std::sin(0.37 * static_cast<double>(k)));
  f.li = static_cast<float>(0.5 + 0.4 * std::cos(0.23 * static_cast<double>(k)));
  f.jaw = static_cast<float>(0.3 + 0.25 * std::sin(0.11 * static_cast<double>(k) + 1.0));
  for (int v = 0; v < kVisemeCount; ++v)
    f.visemes[static_cast<std::size_t>(v)] =
        static_cast<float>(0.5 + 0.45 * std::sin(0.05 * static_cast<double>(k) + 0.7 * v));
  return f;
}

// A UDP port on 127.0.0.1 that was free a moment ago. The tests that use one hold the
// devices_and_ports lock (tests/CMakeLists.txt), so no other test takes it meanwhile.
inline std::uint16_t free_port() {
  net::UdpSocket s = net::UdpSocket::bound(net::ListenerConfig::loopback(0).local);
  return s.local_endpoint().port();
}

}  // namespace jali::test
