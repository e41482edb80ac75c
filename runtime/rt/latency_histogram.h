#pragma once
// A log-linear histogram of non-negative integer values (durations in ns), in the manner of
// HdrHistogram (G. Tene): each power of two is split into 2^SubBits linear sub-buckets, so a
// recorded value is known to within 2^-SubBits of itself and values below 2^SubBits exactly.
// Range 0 .. 2^40 ns (~18 min); larger values are counted in the top bucket (max() stays exact).
// Every value is counted (no sampling); count, min, max and mean are exact, quantiles come from
// the counts.
//
// Threads: one writer at a time; readers on any thread. The counters are relaxed atomics that
// the writer updates with a plain load and store (no read-modify-write: it is the only writer),
// so record() costs what plain increments do and never allocates, locks or blocks (real-time
// threads record into it). A reading taken while the writer runs sees every counter exact, but
// not all at one instant. Copy and merge() once the writers have stopped.
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cstdint>
#include <limits>

namespace jali::rt {

template <int SubBits>
class LatencyHistogram {
 public:
  static constexpr int kSubBits = SubBits;
  static constexpr std::int64_t kSub = std::int64_t{1} << kSubBits;
  static constexpr int kMaxBits = 40;
  static constexpr int kBuckets = (kMaxBits - kSubBits + 1) * static_cast<int>(kSub);

  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram& o) noexcept { *this = o; }
  LatencyHistogram& operator=(const LatencyHistogram& o) noexcept {
    for (int i = 0; i < kBuckets; ++i) set(counts_[at(i)], get(o.counts_[at(i)]));
    set(total_, get(o.total_));
    set(max_, get(o.max_));
    set(min_, get(o.min_));
    set(sum_, get(o.sum_));
    return *this;
  }

  // The writer. Negative values count as 0.
  void record(std::int64_t value) noexcept {
    if (value < 0) value = 0;
    auto& bucket = counts_[at(index_of(value))];
    set(bucket, get(bucket) + 1);
    set(total_, get(total_) + 1);
    if (value > get(max_)) set(max_, value);
    if (value < get(min_)) set(min_, value);
    set(sum_, get(sum_) + static_cast<double>(value));
  }

  // The writer: adds another histogram's recordings (one whose writer has stopped).
  void merge(const LatencyHistogram& o) noexcept {
    for (int i = 0; i < kBuckets; ++i) set(counts_[at(i)], get(counts_[at(i)]) + get(o.counts_[at(i)]));
    set(total_, get(total_) + get(o.total_));
    set(max_, std::max(get(max_), get(o.max_)));
    set(min_, std::min(get(min_), get(o.min_)));
    set(sum_, get(sum_) + get(o.sum_));
  }

  std::uint64_t count() const noexcept { return get(total_); }
  std::int64_t max() const noexcept { return count() ? get(max_) : 0; }
  std::int64_t min() const noexcept { return count() ? get(min_) : 0; }
  double mean() const noexcept { return count() ? get(sum_) / static_cast<double>(count()) : 0.0; }

  // The smallest bucket upper bound below or at which at least a fraction q (0..1) of the
  // recordings lie, capped by the exact maximum; 0 when empty. q = 1 gives max().
  std::int64_t quantile(double q) const noexcept {
    std::array<std::uint64_t, kBuckets> c;
    std::uint64_t total = 0;  // from this snapshot of the buckets, so the rank always exists
    for (int i = 0; i < kBuckets; ++i) total += c[at(i)] = get(counts_[at(i)]);
    if (total == 0) return 0;
    const std::int64_t top = get(max_);
    q = std::clamp(q, 0.0, 1.0);
    auto rank = static_cast<std::uint64_t>(q * static_cast<double>(total) + 0.999999999);
    rank = std::clamp<std::uint64_t>(rank, 1, total);
    std::uint64_t seen = 0;
    for (int i = 0; i < kBuckets; ++i) {
      seen += c[at(i)];
      if (seen >= rank) return std::min(upper_of(i), top);
    }
    return top;
  }

  // Bucket of a value: values below kSub map to themselves; above, the kSubBits bits after the
  // leading one select the sub-bucket of the value's octave.
  static int index_of(std::int64_t value) noexcept {
    auto v = static_cast<std::uint64_t>(value);
    const std::uint64_t top = (std::uint64_t{1} << kMaxBits) - 1;
    if (v > top) v = top;
    if (v < static_cast<std::uint64_t>(kSub)) return static_cast<int>(v);
    const int shift = std::bit_width(v) - 1 - kSubBits;  // >= 0
    const auto sub = static_cast<int>((v >> shift) & static_cast<std::uint64_t>(kSub - 1));
    return (shift + 1) * static_cast<int>(kSub) + sub;
  }
  // Largest value that maps to bucket i.
  static std::int64_t upper_of(int i) noexcept {
    if (i < kSub) return i;
    const int shift = i / static_cast<int>(kSub) - 1;
    const std::int64_t sub = i % kSub;
    return ((kSub + sub + 1) << shift) - 1;
  }

 private:
  template <class T>
  static T get(const std::atomic<T>& a) noexcept {
    return a.load(std::memory_order_relaxed);
  }
  template <class T>
  static void set(std::atomic<T>& a, T v) noexcept {
    a.store(v, std::memory_order_relaxed);
  }
  static std::size_t at(int i) noexcept { return static_cast<std::size_t>(i); }

  std::array<std::atomic<std::uint64_t>, kBuckets> counts_{};
  std::atomic<std::uint64_t> total_{0};
  std::atomic<std::int64_t> max_{0};
  std::atomic<std::int64_t> min_{std::numeric_limits<std::int64_t>::max()};
  std::atomic<double> sum_{0.0};
};

// 128 sub-buckets an octave (0.8 %, 34 KB): the benchmark's figures.
using FineHistogram = LatencyHistogram<7>;
// 4 sub-buckets an octave (25 %, 1.2 KB): small enough for one per stream.
using CoarseHistogram = LatencyHistogram<2>;

}  // namespace jali::rt
