#pragma once
// An immutable lookup table (a window, filter taps, a band mask) that every stream building the
// same one shares. A real-time worker serves hundreds of streams one device period at a time,
// so by a stream's next block its own copies of these tables have left the cache; one shared
// copy stays there (BM_AnalysisRoundRobin48k: 512 streams in turn cost ~40 % more per
// stream-second than one).
//
// Tables are interned by content when built: equal values give the same storage, whoever asked
// first. Construction only (allocates, and takes a lock on the intern set: several control
// threads may build pipelines at once); reading is plain memory access, and the values are those
// the caller computed, so results are bit for bit what a private copy gives.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace jali::analysis {

template <typename T>
class SharedTable {
 public:
  SharedTable() = default;
  explicit SharedTable(std::vector<T> values);

  const T* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }
  std::span<const T> span() const noexcept { return {data_, size_}; }

 private:
  std::shared_ptr<const std::vector<T>> owner_;
  const T* data_ = nullptr;
  std::size_t size_ = 0;
};

extern template class SharedTable<float>;
extern template class SharedTable<double>;

}  // namespace jali::analysis
