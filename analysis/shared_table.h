#pragma once
// An immutable lookup table (a window, filter taps, a band mask), held by shared ownership so
// that streams with the same configuration can read one copy. A real-time worker serves
// hundreds of streams one device period at a time, so by a stream's next block its own copies of
// these tables have left the cache; one shared copy stays there (BM_AnalysisRoundRobin48k).
//
// Sharing is the owner's choice: FeatureConfig::table_interner, when set, swaps each table for
// the interner's equal one after construction. The interner lives outside analysis/ (it has to
// be safe to call from several threads: runtime/analysis_tables.h); reading a table is plain
// memory access and the values are bit for bit those computed, shared or not.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace jali::analysis {

template <typename T>
class SharedTable {
 public:
  SharedTable() = default;
  explicit SharedTable(std::vector<T> values)
      : SharedTable(std::make_shared<const std::vector<T>>(std::move(values))) {}
  explicit SharedTable(std::shared_ptr<const std::vector<T>> storage)
      : storage_(std::move(storage)), data_(storage_->data()), size_(storage_->size()) {}

  const T* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }
  std::span<const T> span() const noexcept { return {data_, size_}; }
  const std::shared_ptr<const std::vector<T>>& storage() const noexcept { return storage_; }

 private:
  std::shared_ptr<const std::vector<T>> storage_;
  const T* data_ = nullptr;
  std::size_t size_ = 0;
};

// Gives back a table with the same values (bytes), possibly one that other objects share.
// Called at construction only.
class TableInterner {
 public:
  virtual ~TableInterner() = default;
  virtual SharedTable<float> intern(const SharedTable<float>& table) = 0;
  virtual SharedTable<double> intern(const SharedTable<double>& table) = 0;
};

}  // namespace jali::analysis
