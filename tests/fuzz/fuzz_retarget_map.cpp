// Fuzz target: the retargeting-map parser (net/retarget_map.h). Any text either loads or throws
// jali::InputError naming the file; a loaded map applies to a frame with values in 0..1.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "coarticulation/vocabulary/input_error.h"
#include "net/retarget_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    jali::net::Retargeter r(jali::net::RetargetMap::parse(text, "fuzz.map"));
    jali::Frame f;
    f.ja = 0.5f;
    f.li = 0.5f;
    f.jaw = 0.5f;
    f.visemes.fill(0.5f);
    for (const float v : r.apply(f))
      if (!(v >= 0.0f && v <= 1.0f)) std::abort();
  } catch (const jali::InputError& e) {
    if (std::string_view(e.what()).substr(0, 8) != "fuzz.map") std::abort();
  }
  return 0;
}
