#pragma once
// HdrHistogram: a log-linear histogram of non-negative integer values (nanoseconds here) in the
// manner of HdrHistogram (G. Tene): 128 linear sub-buckets per power of two, so every recorded
// value is known to within 1/128 (0.8 %) and values below 128 exactly. Every value is counted (no
// sampling); quantiles come from the counts. Range 0 .. 2^40 ns (~18 min); larger values are
// clamped into the top bucket (and still counted in max()).
//
// Threads: one writer at a time, no internal synchronisation; merge() copies of per-thread
// histograms on the control thread after the writers stopped. record() never allocates.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>

namespace jali::bench {

class HdrHistogram {
 public:
  static constexpr int kSubBits = 7;
  static constexpr std::int64_t kSub = std::int64_t{1} << kSubBits;  // 128
  static constexpr int kMaxBits = 40;
  static constexpr int kBuckets = (kMaxBits - kSubBits + 1) * static_cast<int>(kSub);

  void record(std::int64_t value) noexcept {
    if (value < 0) value = 0;
    ++counts_[static_cast<std::size_t>(index_of(value))];
    ++total_;
    max_ = std::max(max_, value);
    min_ = std::min(min_, value);
    sum_ += static_cast<double>(value);
  }

  void merge(const HdrHistogram& o) noexcept {
    for (int i = 0; i < kBuckets; ++i) counts_[static_cast<std::size_t>(i)] += o.counts_[static_cast<std::size_t>(i)];
    total_ += o.total_;
    max_ = std::max(max_, o.max_);
    min_ = std::min(min_, o.min_);
    sum_ += o.sum_;
  }

  std::uint64_t count() const noexcept { return total_; }
  std::int64_t max() const noexcept { return total_ ? max_ : 0; }
  std::int64_t min() const noexcept { return total_ ? min_ : 0; }
  double mean() const noexcept { return total_ ? sum_ / static_cast<double>(total_) : 0.0; }

  // The smallest bucket upper bound below or at which at least a fraction q (0..1) of the
  // recordings lie, capped by the exact maximum; 0 when empty. q = 1 gives max().
  std::int64_t quantile(double q) const noexcept {
    if (total_ == 0) return 0;
    q = std::clamp(q, 0.0, 1.0);
    auto rank = static_cast<std::uint64_t>(q * static_cast<double>(total_) + 0.999999999);
    rank = std::clamp<std::uint64_t>(rank, 1, total_);
    std::uint64_t seen = 0;
    for (int i = 0; i < kBuckets; ++i) {
      seen += counts_[static_cast<std::size_t>(i)];
      if (seen >= rank) return std::min(upper_of(i), max_);
    }
    return max_;
  }

  // Bucket of a value: values < 128 map to themselves; above, the top 7 bits after the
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
  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t total_ = 0;
  std::int64_t max_ = 0;
  std::int64_t min_ = std::numeric_limits<std::int64_t>::max();
  double sum_ = 0.0;
};

}  // namespace jali::bench
