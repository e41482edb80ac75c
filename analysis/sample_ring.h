#pragma once
// A history of the most recent samples of a stream, addressed by absolute sample index.
// Every sample is stored twice (at i and i + capacity), so any run of up to `capacity`
// consecutive samples is one contiguous span: windows never need to be copied out of a
// wrapped ring. Sized once at construction; push/read never allocate.
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace jali::analysis {

template <typename T>
class SampleRing {
 public:
  SampleRing() = default;
  explicit SampleRing(std::size_t min_capacity) {
    capacity_ = 1;
    while (capacity_ < min_capacity) capacity_ *= 2;
    data_.assign(2 * capacity_, T{});
  }

  std::size_t capacity() const noexcept { return capacity_; }
  // Absolute index one past the newest sample.
  std::int64_t end() const noexcept { return end_; }

  void push(T v) noexcept {
    const std::size_t i = static_cast<std::size_t>(end_) & (capacity_ - 1);
    data_[i] = v;
    data_[i + capacity_] = v;
    ++end_;
  }

  // Appends values.size() <= capacity samples: the same as pushing them one by one.
  void push(std::span<const T> values) noexcept {
    std::size_t done = 0;
    while (done < values.size()) {
      const std::size_t i = static_cast<std::size_t>(end_) & (capacity_ - 1);
      const std::size_t n = std::min(values.size() - done, capacity_ - i);  // up to the wrap
      std::copy_n(values.data() + done, n, data_.data() + i);
      std::copy_n(values.data() + done, n, data_.data() + i + capacity_);
      done += n;
      end_ += static_cast<std::int64_t>(n);
    }
  }

  // Samples [first, first + n); first >= end() - capacity() and first + n <= end(), n <= capacity.
  std::span<const T> view(std::int64_t first, std::size_t n) const noexcept {
    const std::size_t i = static_cast<std::size_t>(first) & (capacity_ - 1);
    return {data_.data() + i, n};
  }

 private:
  std::vector<T> data_;
  std::size_t capacity_ = 0;
  std::int64_t end_ = 0;
};

}  // namespace jali::analysis
