#include "architecture/include_rules.h"

#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace jali::test {

std::string IncludeRules::folder_of(const std::string& path) const {
  std::string best;
  for (const auto& [folder, _] : may_include) {
    const bool inside = path.size() > folder.size() && path.compare(0, folder.size(), folder) == 0 &&
                        path[folder.size()] == '/';
    if (inside && folder.size() > best.size()) best = folder;
  }
  return best;
}

IncludeRules read_include_rules(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  IncludeRules rules;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": expected 'folder: folders...'");
    std::istringstream head(line.substr(0, colon));
    std::string folder;
    head >> folder;
    auto& targets = rules.may_include[folder];
    std::istringstream rest(line.substr(colon + 1));
    for (std::string target; rest >> target;) targets.insert(target);
  }
  return rules;
}

std::vector<std::string> include_violations(const fs::path& root, const IncludeRules& rules) {
  static const std::regex include_line(R"re(^\s*#\s*include\s+"([^"]+)")re");
  std::vector<std::string> out;
  std::set<std::string> tops;  // the top-level folders the table's folders are in
  for (const auto& [folder, _] : rules.may_include) tops.insert(folder.substr(0, folder.find('/')));
  for (const auto& top : tops) {
    if (!fs::is_directory(root / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp" && ext != ".c")) continue;
      const std::string path = fs::relative(entry.path(), root).generic_string();
      const std::string from = rules.folder_of(path);
      if (from.empty()) {
        out.push_back(path + ": is in no folder of the table");
        continue;
      }
      std::ifstream in(entry.path());
      std::string line;
      for (int number = 1; std::getline(in, line); ++number) {
        std::smatch m;
        if (!std::regex_search(line, m, include_line)) continue;
        const std::string target = m[1];
        if (target.find('/') == std::string::npos) continue;  // beside the file (or generated)
        const std::string to = rules.folder_of(target);
        if (to.empty() || to == from) continue;  // not a project folder, or the file's own
        if (!rules.may_include.at(from).contains(to))
          out.push_back(path + ":" + std::to_string(number) + ": includes " + target + " (" + from +
                        " -> " + to + " is not an arrow)");
      }
    }
  }
  return out;
}

std::vector<std::string> arrow_loops(const IncludeRules& rules) {
  std::vector<std::string> loops;
  std::map<std::string, int> state;  // 0 unseen, 1 on the path, 2 done
  std::vector<std::string> path;
  std::function<void(const std::string&)> visit = [&](const std::string& folder) {
    state[folder] = 1;
    path.push_back(folder);
    if (const auto it = rules.may_include.find(folder); it != rules.may_include.end()) {
      for (const auto& next : it->second) {
        if (state[next] == 1) {
          std::string loop;
          bool on = false;
          for (const auto& f : path) {
            on = on || f == next;
            if (on) loop += f + " -> ";
          }
          loops.push_back(loop + next);
        } else if (state[next] == 0) {
          visit(next);
        }
      }
    }
    path.pop_back();
    state[folder] = 2;
  };
  for (const auto& [folder, _] : rules.may_include)
    if (state[folder] == 0) visit(folder);
  return loops;
}

}  // namespace jali::test
