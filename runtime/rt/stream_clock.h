#pragma once
// A stream's clock: its sample counter is the media time (docs/engine.md), and it keeps the mapping
// from media time to wall time (steady_clock ns) and the accounting of gaps.
//
// Owned by the one thread that consumes the stream (the engine worker); not thread-safe, never
// allocates, every member is noexcept.
//
// Gaps: audio that never arrived (a device xrun, a block dropped by a full ring, network loss)
// shows up as a chunk whose first sample index is beyond the next expected one. The clock
// advances media time over the gap and counts it, so phonemes stamped in media time keep their
// place. A chunk that starts before the next expected sample (a source that repeats audio) is
// never allowed to move time backwards: observe() says how many of its leading frames to skip.
//
// Wall mapping: a sample is "available" at wall time offset + sample/rate. The offset is the
// least-delayed arrival seen (arrival_ns of a chunk minus the media time of its end): jitter in
// block delivery only ever adds delay, so the minimum is the honest estimate. So that clock drift
// between the device crystal and steady_clock cannot make it stale, the minimum creeps upward by
// kDriftAllowance of elapsed media time (100 ppm; consumer sound cards are specified to about
// ±50 ppm) before each new arrival is compared with it.
#include <cstddef>
#include <cstdint>

#include "coarticulation/vocabulary/media_time.h"

namespace jali::rt {

struct ClockUpdate {
  std::uint64_t gap_frames = 0;   // frames of missing audio just before this chunk (0: contiguous)
  std::uint64_t skip_frames = 0;  // leading frames of this chunk already covered: discard them
};

class StreamClock {
 public:
  static constexpr double kDriftAllowance = 1e-4;

  // Throws std::invalid_argument unless 1 <= sample_rate <= 1'000'000 Hz.
  explicit StreamClock(int sample_rate);

  int sample_rate() const noexcept { return sample_rate_; }

  // Media time of a sample index (its start): sample / rate seconds.
  MediaTime media_time(std::uint64_t sample) const noexcept;
  // Index of the sample that contains media time t (floor; t < 0 gives 0).
  std::uint64_t sample_at(MediaTime t) const noexcept;

  // Accounts for `frames` samples starting at stream index `first_sample` that arrived at
  // `arrival_ns`. Call once per chunk, in the order the chunks are consumed.
  ClockUpdate observe(std::uint64_t first_sample, std::size_t frames,
                      std::int64_t arrival_ns) noexcept;

  // Samples of media time accounted for so far (audio plus gaps): the next expected index.
  std::uint64_t next_sample() const noexcept { return next_sample_; }
  MediaTime now() const noexcept { return media_time(next_sample_); }

  std::uint64_t gap_count() const noexcept { return gap_count_; }
  std::uint64_t gap_frames() const noexcept { return gap_frames_; }
  std::uint64_t overlap_count() const noexcept { return overlap_count_; }
  std::uint64_t overlap_frames() const noexcept { return overlap_frames_; }

  // Wall mapping (valid once a chunk with frames > 0 was observed).
  bool has_wall_mapping() const noexcept { return has_mapping_; }
  // Estimated steady_clock time (ns) at which media time t was available.
  std::int64_t wall_ns(MediaTime t) const noexcept;
  // Media time available at steady_clock time `wall` (may be beyond now() for future walls).
  MediaTime media_at_wall(std::int64_t wall) const noexcept;
  // How late the last chunk arrived compared with the mapping (>= 0 ns; delivery jitter).
  std::int64_t last_lateness_ns() const noexcept { return last_lateness_ns_; }

 private:
  double samples_to_ns(std::uint64_t samples) const noexcept;

  int sample_rate_;
  std::uint64_t next_sample_ = 0;
  std::uint64_t gap_count_ = 0;
  std::uint64_t gap_frames_ = 0;
  std::uint64_t overlap_count_ = 0;
  std::uint64_t overlap_frames_ = 0;
  bool has_mapping_ = false;
  double offset_ns_ = 0.0;             // wall time of sample 0, least-delayed estimate
  std::uint64_t mapped_end_ = 0;       // sample index at which offset_ns_ was last updated
  std::int64_t last_lateness_ns_ = 0;
};

}  // namespace jali::rt
