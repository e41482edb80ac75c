// The OSC time tag of `jali stream` frames is the frame's presentation time (docs/protocol.md,
// docs/protocol.md "Time tags"): the wall time at which the sound at t_k was replayed, on the
// stream's clock — not the moment the frame was sent. A frame can only go out once audio up to
// t_k + L has arrived, so every frame reaches the receiver at least L after its tag, and the
// tags follow media time.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>

#include "tools/cli_support.h"
#include "tools/osc_receiver.h"

using jali::test::corpus;
using jali::test::run_jali;

TEST_CASE("jali stream --realtime --osc: time tag = when the frame's sound was replayed",
          "[stream][osc][timetag][devices_and_ports]") {
  jali::test::OscReceiver receiver;
  const double latency_ms = 100.0;
  const double duration = 1.849252;  // espeak_bilabial.wav
  const std::string base = corpus("espeak_bilabial");
  const auto r = run_jali("stream " + base + ".wav --phonemes " + base + ".TextGrid --realtime --latency 100 --osc " +
                          receiver.endpoint());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  REQUIRE(receiver.wait_for("/jali/frame", 111));
  const auto frames = receiver.messages("/jali/frame");
  REQUIRE(frames.size() == 111);

  const double t0 = frames.front().numbers[2];
  const std::int64_t tag0 = frames.front().tag_unix_ns;
  std::vector<double> lag_ms;  // arrival - tag
  double worst_spacing_ms = 0.0, min_lag_ms = 1e9;
  for (const auto& f : frames) {
    const double t = f.numbers[2];  // /jali/frame ihdfff: stream, k, t, JA, LI, jaw
    const double lag = static_cast<double>(f.arrival_unix_ns - f.tag_unix_ns) * 1e-6;
    // The tags follow media time: tag_k - tag_0 = t_k - t_0, up to how much less late a later
    // block came than the first (the clock keeps the least-delayed mapping).
    worst_spacing_ms = std::max(worst_spacing_ms, std::abs(static_cast<double>(f.tag_unix_ns - tag0) * 1e-6 - (t - t0) * 1e3));
    // Frames whose t_k + L lies inside the audio were released by audio up to t_k + L; the last
    // ones by the end of the input, sooner.
    if (t + latency_ms * 1e-3 <= duration - 0.02) {
      lag_ms.push_back(lag);
      min_lag_ms = std::min(min_lag_ms, lag);
    }
  }
  std::sort(lag_ms.begin(), lag_ms.end());
  const double median = lag_ms[lag_ms.size() / 2];
  std::printf("jali stream --realtime --latency 100 time tags: arrival - tag min %.2f ms, median %.2f ms; "
              "tag spacing off media time by at most %.2f ms\n",
              min_lag_ms, median, worst_spacing_ms);
  // Emit-time tags (what they were) give ~0 here.
  CHECK(min_lag_ms >= latency_ms - 1.0);
  CHECK(median <= latency_ms + 50.0);
  CHECK(worst_spacing_ms < 20.0);
}
