#include "streaming_intensity.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "lanes.h"

namespace jali::analysis {

namespace {

constexpr int kMaxChunk = 256;

using Eight = float __attribute__((vector_size(32)));

using Four = double __attribute__((vector_size(32)));

// The eight lanes' sum in double, always in the same order (the halves lane by lane, then
// pairwise), without waiting on one addition after another.
[[gnu::always_inline]] inline double fold(const Eight& a) noexcept {
  const Four lo = {a[0], a[1], a[2], a[3]}, hi = {a[4], a[5], a[6], a[7]};
  const Four t = lo + hi;
  return (t[0] + t[1]) + (t[2] + t[3]);
}

struct Sums {
  double d = 0.0, wd = 0.0, wd2 = 0.0;
};

// Over n samples x with the window's weights w, about a reference r (d = x - r): the sums of d,
// w d and w d^2, in two sets of eight float lanes (even and odd steps, so that one step's
// additions need not wait for the last's; the rest in lane 0 of the first set). The same
// inputs always give the same sums.
JALI_WIDE_VECTOR_CLONES Sums sums_about(const float* x, const float* w, int n, float r) noexcept {
  Eight a0 = {}, a1 = {}, a2 = {}, b0 = {}, b1 = {}, b2 = {};
  int i = 0;
  for (; i + 16 <= n; i += 16) {
    Eight xv, wv, yv, uv;
    std::memcpy(&xv, x + i, sizeof xv);
    std::memcpy(&wv, w + i, sizeof wv);
    std::memcpy(&yv, x + i + 8, sizeof yv);
    std::memcpy(&uv, w + i + 8, sizeof uv);
    const Eight d = xv - r, e = yv - r;
    const Eight wd = wv * d, we = uv * e;
    a0 += d;
    a1 += wd;
    a2 += wd * d;
    b0 += e;
    b1 += we;
    b2 += we * e;
  }
  for (; i < n; ++i) {
    const float d = x[i] - r;
    const float wd = w[i] * d;
    a0[0] += d;
    a1[0] += wd;
    a2[0] += wd * d;
  }
  return {fold(a0) + fold(b0), fold(a1) + fold(b1), fold(a2) + fold(b2)};
}

}  // namespace

struct StreamingIntensity::Chunk {
  const float* x = nullptr;  // its samples that exist
  std::size_t n = 0;
  float reference = 0.0f;    // its first sample

  Chunk(std::span<const float> samples, std::size_t count) noexcept
      : x(samples.data()), n(count), reference(count > 0 ? samples[0] : 0.0f) {}
};

StreamingIntensity::StreamingIntensity(IntensityWindow window, double sample_rate, double step, int max_open_frames)
    : window_(std::move(window)), sample_rate_(sample_rate), step_(step) {
  // A window longer than a chunk starts in a chunk that is whole by the time the window has all
  // its samples: every frame asked for has been started.
  chunk_ = kMaxChunk;
  while (chunk_ > 8 && chunk_ >= 2 * window_.half() + 1) chunk_ /= 2;
  if (chunk_ >= 2 * window_.half() + 1) throw std::invalid_argument("intensity window too short");
  if (max_open_frames < 1) throw std::invalid_argument("intensity: max_open_frames must be >= 1");
  open_.resize(static_cast<std::size_t>(max_open_frames));
}

std::int64_t StreamingIntensity::centre(std::int64_t k) const noexcept {
  return static_cast<std::int64_t>(std::floor(static_cast<double>(k) * step_ * sample_rate_ + 1e-6));
}

std::int64_t StreamingIntensity::window_end(std::int64_t k, std::int64_t limit) const noexcept {
  return std::min(centre(k) + window_.half() + 1, limit);
}

StreamingIntensity::Moments StreamingIntensity::start_frame(std::int64_t k, const Chunk& chunk,
                                                            std::int64_t chunk_start) const noexcept {
  Moments m;
  m.start = centre(k) - window_.half();
  // The reference is the window's first sample, so that a constant window sums exact zeros.
  const std::int64_t first = std::max<std::int64_t>(m.start, 0) - chunk_start;
  m.reference = first >= 0 && first < static_cast<std::int64_t>(chunk.n) ? chunk.x[first] : 0.0f;
  return m;
}

void StreamingIntensity::add(Moments& m, const Chunk& chunk, std::int64_t chunk_start, std::int64_t from,
                             std::int64_t to) const noexcept {
  const std::int64_t window_first = std::max<std::int64_t>(m.start, 0);
  const std::int64_t window_to = std::min(to, m.start + 2 * window_.half() + 1);
  from = std::max(from, window_first);
  if (window_to <= from) return;
  const auto at = static_cast<std::size_t>(from - chunk_start);
  const auto w_at = static_cast<std::size_t>(from - m.start), w_to = static_cast<std::size_t>(window_to - m.start);
  const auto count = static_cast<int>(window_to - from);
  const float* w = window_.weights().data() + w_at;
  const auto cw = window_.cumulative_weights();
  const double sum_w = cw[w_to] - cw[w_at];
  m.w += sum_w;
  // The window's first samples are summed about the frame's reference; a later chunk about its
  // own first sample (its deviations stay small whatever came before), then moved to the
  // frame's reference: d = d_c + e.
  const bool first = from == window_first;
  const Sums s = sums_about(chunk.x + at, w, count, first ? m.reference : chunk.reference);
  const double e = first ? 0.0 : static_cast<double>(chunk.reference) - static_cast<double>(m.reference);  // exact
  m.d += s.d + e * static_cast<double>(count);
  m.wd += s.wd + e * sum_w;
  m.wd2 += s.wd2 + 2.0 * e * s.wd + e * e * sum_w;
}

void StreamingIntensity::add_chunk(std::span<const float> x, std::int64_t first_open, std::int64_t limit) noexcept {
  const std::int64_t a = added_until_, b = a + chunk_;
  const std::int64_t present = std::clamp<std::int64_t>(limit - a, 0, chunk_);
  const Chunk chunk(x, static_cast<std::size_t>(present));
  const int half = window_.half();
  // The frames whose windows begin in this chunk (or, for the first chunk, before the stream)
  // start here.
  for (; centre(started_) - half < b; ++started_)
    if (started_ >= first_open) moments(started_) = start_frame(started_, chunk, a);
  for (std::int64_t k = first_open; k < started_; ++k) add(moments(k), chunk, a, a, a + present);
  added_until_ = b;
}

double StreamingIntensity::power(std::int64_t k, std::span<const float> tail, std::int64_t limit) noexcept {
  const std::int64_t end = window_end(k, limit);
  // The part of the window past the last whole chunk, summed as its chunk will be.
  const std::int64_t present = std::clamp<std::int64_t>(end - added_until_, 0, static_cast<std::int64_t>(tail.size()));
  const Chunk rest(tail, static_cast<std::size_t>(present));
  // A window clipped by the end of the stream can begin in that last chunk: it starts here as
  // it would have there.
  for (; started_ <= k; ++started_) moments(started_) = start_frame(started_, rest, added_until_);
  Moments& m = moments(k);
  if (present > 0) add(m, rest, added_until_, added_until_, added_until_ + present);
  const std::int64_t first = std::max<std::int64_t>(m.start, 0);
  const std::int64_t n = end - first;
  if (n <= 0 || !(m.w > 0.0)) return 0.0;
  const double delta = m.d / static_cast<double>(n);
  const double sum_wd2 = m.wd2 - 2.0 * delta * m.wd + delta * delta * m.w;
  return std::max(0.0, sum_wd2) / m.w;
}

}  // namespace jali::analysis
