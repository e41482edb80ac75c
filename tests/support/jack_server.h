#pragma once
// Test helper: is a JACK server running? (tools/scripts/test.sh always starts one, with the
// dummy driver, so device tests run in CI; a developer's machine without one skips them.)
#include <catch2/catch.hpp>
#include <jack/jack.h>

namespace jali::test {

inline bool jack_server_running() {
  jack_status_t status{};
  jack_client_t* c = jack_client_open("jali_probe", JackNoStartServer, &status);
  if (c == nullptr) return false;
  jack_client_close(c);
  return true;
}

// In a device test: `if (skip_without_jack()) return;`. Warns with how to start a server and
// records the skip as the test's one assertion (ctest runs Catch with --warn NoAssertions).
inline bool skip_without_jack() {
  if (jack_server_running()) return false;
  WARN("SKIPPED: no JACK server running (tools/scripts/test.sh starts one; by hand: "
       "source tools/scripts/jack-dummy.sh; start_jack_dummy)");
  SUCCEED("skipped: no JACK server");
  return true;
}

}  // namespace jali::test
