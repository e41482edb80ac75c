#include "runtime/rt/idle_halts.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace jali::rt {

std::int64_t idle_halts_so_far() noexcept try {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::int64_t halts = 0;
  bool seen = false;
  for (const auto& cpu : fs::directory_iterator("/sys/devices/system/cpu", ec)) {
    const std::string name = cpu.path().filename().string();
    if (name.rfind("cpu", 0) != 0 || name.size() == 3 || name.find_first_not_of("0123456789", 3) != std::string::npos)
      continue;
    for (const auto& state : fs::directory_iterator(cpu.path() / "cpuidle", ec)) {
      std::ifstream name_file(state.path() / "name"), usage_file(state.path() / "usage");
      std::string state_name;
      std::int64_t usage = 0;
      if (!std::getline(name_file, state_name) || !(usage_file >> usage)) continue;
      seen = true;
      if (state_name != "POLL") halts += usage;
    }
  }
  return seen ? halts : -1;
} catch (const std::exception&) {  // a CPU going offline mid-walk, say: no figure
  return -1;
}

}  // namespace jali::rt
