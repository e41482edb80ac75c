#pragma once
// Media time: seconds since a stream began (sample_index / sample_rate of that stream).
// A strong type so that media time, wall time and durations are never mixed by accident.
#include <compare>

namespace jali {

struct MediaTime {
  double seconds = 0.0;

  constexpr MediaTime() = default;
  constexpr explicit MediaTime(double s) : seconds(s) {}
  constexpr auto operator<=>(const MediaTime&) const = default;
  constexpr MediaTime operator+(double d) const { return MediaTime{seconds + d}; }
  constexpr MediaTime operator-(double d) const { return MediaTime{seconds - d}; }
  constexpr double operator-(MediaTime o) const { return seconds - o.seconds; }
};

}  // namespace jali
