#include "runtime/pipeline/analysis_tables.h"

#include <cstdint>
#include <cstring>
#include <mutex>
#include <unordered_map>

namespace jali {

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
class InternSet {
 public:
  analysis::SharedTable<T> intern(const analysis::SharedTable<T>& table) {
    if (table.storage() == nullptr) return table;
    const std::size_t bytes = table.size() * sizeof(T);
    const std::uint64_t h = hash_bytes(table.data(), bytes);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto [first, last] = tables_.equal_range(h);
    for (auto it = first; it != last; ++it) {
      const std::vector<T>& t = *it->second;
      if (t.size() == table.size() && std::memcmp(t.data(), table.data(), bytes) == 0)
        return analysis::SharedTable<T>(it->second);
    }
    tables_.emplace(h, table.storage());
    return table;
  }

 private:
  std::mutex mutex_;
  std::unordered_multimap<std::uint64_t, std::shared_ptr<const std::vector<T>>> tables_;
};

class ProcessTables final : public analysis::TableInterner {
 public:
  analysis::SharedTable<float> intern(const analysis::SharedTable<float>& t) override { return floats_.intern(t); }
  analysis::SharedTable<double> intern(const analysis::SharedTable<double>& t) override { return doubles_.intern(t); }

 private:
  InternSet<float> floats_;
  InternSet<double> doubles_;
};

}  // namespace

analysis::TableInterner& shared_analysis_tables() {
  static ProcessTables tables;  // lives until exit; holds one copy of each distinct table
  return tables;
}

}  // namespace jali
