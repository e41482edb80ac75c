#pragma once
// Writing a command's result: to stdout for "-" (or an empty path), otherwise atomically
// through a StagedFile — the text goes to a temporary file beside the target, which is renamed
// over it only once complete, so an error never leaves a half-written output file behind.
#include <string>
#include <string_view>

namespace jali {

// Throws InputError naming the path if the file cannot be written.
void write_output(const std::string& path, std::string_view content);

}  // namespace jali
