#include "runtime/formats/output_file.h"

#include <cstdio>

#include "runtime/formats/staged_file.h"

namespace jali {

void write_output(const std::string& path, std::string_view content) {
  if (path.empty() || path == "-") {
    std::fwrite(content.data(), 1, content.size(), stdout);
    std::fflush(stdout);
    return;
  }
  StagedFile file(path);
  file.append(content);
  file.commit();
}

}  // namespace jali
