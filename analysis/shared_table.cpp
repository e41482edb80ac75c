#include "analysis/shared_table.h"

#include <cstdint>
#include <cstring>
#include <mutex>
#include <unordered_map>

namespace jali::analysis {

namespace {

// FNV-1a over the bytes: tables differ in size or in early values, so collisions are rare, and
// a collision only costs a comparison (entries are matched on their bytes).
std::uint64_t hash_bytes(const void* p, std::size_t n) noexcept {
  const auto* b = static_cast<const unsigned char*>(p);
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

template <typename T>
struct InternSet {
  std::mutex mutex;
  std::unordered_multimap<std::uint64_t, std::shared_ptr<const std::vector<T>>> tables;
};

template <typename T>
InternSet<T>& intern_set() {
  static InternSet<T> set;  // lives until exit; holds one copy of each distinct table
  return set;
}

template <typename T>
std::shared_ptr<const std::vector<T>> intern(std::vector<T> values) {
  const std::size_t bytes = values.size() * sizeof(T);
  const std::uint64_t h = hash_bytes(values.data(), bytes);
  InternSet<T>& set = intern_set<T>();
  std::lock_guard<std::mutex> lock(set.mutex);
  const auto [first, last] = set.tables.equal_range(h);
  for (auto it = first; it != last; ++it) {
    const std::vector<T>& t = *it->second;
    if (t.size() == values.size() && std::memcmp(t.data(), values.data(), bytes) == 0) return it->second;
  }
  auto table = std::make_shared<const std::vector<T>>(std::move(values));
  set.tables.emplace(h, table);
  return table;
}

}  // namespace

template <typename T>
SharedTable<T>::SharedTable(std::vector<T> values)
    : owner_(intern(std::move(values))), data_(owner_->data()), size_(owner_->size()) {}

template class SharedTable<float>;
template class SharedTable<double>;

}  // namespace jali::analysis
