#include "runtime/formats/output_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "coarticulation/vocabulary/input_error.h"

#include "runtime/formats/staged_file.h"

namespace jali {

void write_output(const std::string& path, std::string_view content) {
  if (path.empty() || path == "-") {
    // A full disk or a closed pipe behind stdout is an error like any other output's.
    const bool written = std::fwrite(content.data(), 1, content.size(), stdout) == content.size();
    if (std::fflush(stdout) != 0 || !written || std::ferror(stdout))
      throw InputError::at("stdout", 0, std::string("cannot write output: ") + std::strerror(errno));
    return;
  }
  StagedFile file(path);
  file.append(content);
  file.commit();
}

}  // namespace jali
