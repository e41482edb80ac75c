#pragma once
// The architecture check: reads cmake/include_rules.txt (which folder may include which) and
// every quoted #include of the project's source folders, and reports each include that crosses
// folders against the table, and each loop the table's arrows would close.
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace jali::test {

struct IncludeRules {
  std::map<std::string, std::set<std::string>> may_include;  // folder -> folders it may include

  // The longest listed folder that holds `path` (relative to the root), or "" for none.
  std::string folder_of(const std::string& path) const;
};

// Throws std::runtime_error naming the line for a malformed table.
IncludeRules read_include_rules(const std::filesystem::path& file);

// "tools/x.cpp:12: includes runtime/engine/engine.h (tools -> runtime/engine is not an arrow)".
std::vector<std::string> include_violations(const std::filesystem::path& root, const IncludeRules& rules);

// Each cycle of arrows, as "a -> b -> a"; empty when the table is a DAG.
std::vector<std::string> arrow_loops(const IncludeRules& rules);

}  // namespace jali::test
