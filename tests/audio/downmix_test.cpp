#include <catch2/catch.hpp>

#include <vector>

#include "runtime/audio/downmix.h"

using jali::audio::downmix_to_mono;

TEST_CASE("down-mix averages the channels of each frame", "[audio][downmix]") {
  const std::vector<float> stereo = {1.0f, 0.0f, 0.5f, -0.5f, -1.0f, -1.0f};
  std::vector<float> mono(3);
  REQUIRE(downmix_to_mono(stereo, 2, mono) == 3);
  CHECK(mono == std::vector<float>{0.5f, 0.0f, -1.0f});

  const std::vector<float> three = {0.3f, 0.6f, 0.9f};
  std::vector<float> one(1);
  REQUIRE(downmix_to_mono(three, 3, one) == 1);
  CHECK(one[0] == (0.3f + 0.6f + 0.9f) / 3.0f);  // same rule as read_audio_file

  // The same signal on every channel comes out bit-exact.
  const std::vector<float> twin = {0.123f, 0.123f, -0.7f, -0.7f};
  std::vector<float> out(2);
  downmix_to_mono(twin, 2, out);
  CHECK(out == std::vector<float>{0.123f, -0.7f});
}

TEST_CASE("down-mix writes no more than the output holds and refuses no channels", "[audio][downmix]") {
  const std::vector<float> mono_in = {1, 2, 3, 4, 5};
  std::vector<float> out(3, -9.0f);
  CHECK(downmix_to_mono(mono_in, 1, out) == 3);
  CHECK(out == std::vector<float>{1, 2, 3});
  CHECK(downmix_to_mono(mono_in, 0, out) == 0);
  CHECK(downmix_to_mono(mono_in, -2, out) == 0);
  const std::vector<float> partial = {1, 2, 3};  // 1.5 stereo frames: the half frame is ignored
  CHECK(downmix_to_mono(partial, 2, out) == 1);
}
