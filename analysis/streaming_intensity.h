#pragma once
// Praat's intensity of each frame (IntensityWindow: the Kaiser-weighted mean square of the
// mean-subtracted samples), summed as the samples arrive instead of from the window's 64 ms
// of history when the frame is due. Each chunk of samples (256 at 48 kHz), while it is still
// in the cache, adds its share to every frame whose window covers it. A real-time worker serves hundreds of
// streams in turn, so by a stream's next frame its history has left the cache; rereading the
// 3073 samples of a 48 kHz window at every frame was about a fifth of a service
// (BM_PipelineRoundRobin48k/512).
//
// Per frame k it keeps, about a reference r_k (the window's first sample) and with d = x - r_k,
// the sums over its window of d, w d, w d^2 and w; at the end, with delta = sum d / n (the
// window's mean minus r_k),
//   sum w (x - mean)^2 = sum w d^2 - 2 delta sum w d + delta^2 sum w.
// The two sides of that difference are as large as the signal's swing about r_k, not as large
// as a DC offset, and a constant window sums exact zeros (Praat's -300 dB). A later chunk is
// summed about its own first sample r_c (small deviations, so float keeps their digits) and
// moved to r_k in double: with e = r_c - r_k,
//   sum w d^2 = sum w d_c^2 + 2 e sum w d_c + e^2 sum w.
// What a frame sums, and in which order, depends only on the samples' absolute positions
// (chunks start at multiples of chunk()), never on how the stream was split into blocks: frames
// stay bit-identical under any blocking. Sized at construction; the rest is noexcept.
#include <cstdint>
#include <span>
#include <vector>

#include "intensity_window.h"

namespace jali::analysis {

class StreamingIntensity {
 public:
  StreamingIntensity() = default;
  // Frame k is centred on the sample nearest k * step; at most max_open_frames frames are
  // between their first chunk and their power() call at any time.
  StreamingIntensity(IntensityWindow window, double sample_rate, double step, int max_open_frames);

  const IntensityWindow& window() const noexcept { return window_; }
  // Samples per chunk: 256, halved while the window is not longer (so that a window's first
  // chunk is whole by the time the window is).
  int chunk() const noexcept { return chunk_; }
  // Centre sample of frame k (Praat: the sample nearest k * step, sample n centred at (n + 0.5) / fs).
  std::int64_t centre(std::int64_t k) const noexcept;

  // Adds the chunk starting at added_until() (chunk() samples) to the frames >= first_open
  // whose windows cover it. Samples at or after `limit` (the end of the stream, once known)
  // are left out.
  void add_chunk(std::span<const float> x, std::int64_t first_open, std::int64_t limit) noexcept;
  std::int64_t added_until() const noexcept { return added_until_; }

  // Mean power of frame k (>= every frame already asked for), its window clipped to the
  // samples before `limit`. tail: the samples from added_until() on that the window still
  // needs, i.e. window_end(k, limit) - added_until() of them (or none).
  double power(std::int64_t k, std::span<const float> tail, std::int64_t limit) noexcept;
  // One past the last sample of frame k's window, clipped at limit.
  std::int64_t window_end(std::int64_t k, std::int64_t limit) const noexcept;

  void share_tables(TableInterner& tables) { window_.share_tables(tables); }

 private:
  struct Moments {
    double d = 0.0, wd = 0.0, wd2 = 0.0, w = 0.0;  // sums over the window so far, d = x - reference
    float reference = 0.0f;
    std::int64_t start = 0;  // the window's first sample (may be < 0)
  };
  // A chunk's samples and its reference.
  struct Chunk;
  Moments& moments(std::int64_t k) noexcept { return open_[static_cast<std::size_t>(k) % open_.size()]; }
  // Frame k's empty sums, its window beginning in the chunk (or before the stream, chunk 0).
  Moments start_frame(std::int64_t k, const Chunk& chunk, std::int64_t chunk_start) const noexcept;
  // Adds samples [from, to) of the chunk starting at chunk_start to m.
  void add(Moments& m, const Chunk& chunk, std::int64_t chunk_start, std::int64_t from, std::int64_t to) const noexcept;

  IntensityWindow window_;
  double sample_rate_ = 0.0, step_ = 0.0;
  int chunk_ = 256;
  std::vector<Moments> open_;     // frames [first_open, started_), by k mod size
  std::int64_t started_ = 0;      // frames whose first chunk has been added
  std::int64_t added_until_ = 0;  // samples added, a multiple of chunk()
};

}  // namespace jali::analysis
