#pragma once
// A history of the most recent samples of a stream, addressed by absolute sample index.
// The first `longest_view` slots are stored twice (at i and i + capacity), so any run of up to
// `longest_view` consecutive samples is one contiguous span: windows never need to be copied
// out of a wrapped ring. Only those slots, not the whole ring, are doubled: a stream's history
// is long (every window it feeds), its views are short, and each doubled sample is a second
// store to memory that is cold by the stream's next block. Sized once at construction;
// push/read never allocate.
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

namespace jali::analysis {

template <typename T>
class SampleRing {
 public:
  SampleRing() = default;
  // Keeps at least min_capacity samples; views of up to longest_view (default: all of them).
  explicit SampleRing(std::size_t min_capacity, std::size_t longest_view = 0) {
    capacity_ = 1;
    while (capacity_ < min_capacity) capacity_ *= 2;
    mirrored_ = longest_view == 0 ? capacity_ : std::min(longest_view, capacity_);
    data_.assign(capacity_ + mirrored_, T{});
  }

  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t longest_view() const noexcept { return mirrored_; }
  // Absolute index one past the newest sample.
  std::int64_t end() const noexcept { return end_; }

  void push(T v) noexcept {
    const std::size_t i = static_cast<std::size_t>(end_) & (capacity_ - 1);
    data_[i] = v;
    if (i < mirrored_) data_[i + capacity_] = v;
    ++end_;
  }

  // Appends values.size() <= capacity samples: the same as pushing them one by one.
  void push(std::span<const T> values) noexcept {
    std::size_t done = 0;
    while (done < values.size()) {
      const std::size_t i = static_cast<std::size_t>(end_) & (capacity_ - 1);
      const std::size_t n = std::min(values.size() - done, capacity_ - i);  // up to the wrap
      std::copy_n(values.data() + done, n, data_.data() + i);
      if (i < mirrored_) std::copy_n(values.data() + done, std::min(n, mirrored_ - i), data_.data() + i + capacity_);
      done += n;
      end_ += static_cast<std::int64_t>(n);
    }
  }

  // Samples [first, first + n); first >= end() - capacity() and first + n <= end(),
  // n <= longest_view().
  std::span<const T> view(std::int64_t first, std::size_t n) const noexcept {
    assert(n <= mirrored_);
    const std::size_t i = static_cast<std::size_t>(first) & (capacity_ - 1);
    return {data_.data() + i, n};
  }

 private:
  std::vector<T> data_;
  std::size_t capacity_ = 0;
  std::size_t mirrored_ = 0;  // slots [0, mirrored_) are also at + capacity_
  std::int64_t end_ = 0;
};

}  // namespace jali::analysis
