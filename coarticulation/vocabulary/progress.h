#pragma once
// Progress of a long offline job (word recognition, alignment), reported by library code to
// whoever shows it (the command line's progress line). The library never prints.
#include <functional>
#include <string_view>

namespace jali {

// `stage` names the work ("recognizing words"); `fraction` is how much of it is done, 0..1, or
// negative when the stage cannot tell (one long call into a library). Called on the thread
// that does the work, between pieces of it.
using ProgressCallback = std::function<void(std::string_view stage, double fraction)>;

}  // namespace jali
