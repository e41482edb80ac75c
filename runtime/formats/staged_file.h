#pragma once
// A file written incrementally and committed atomically: text is appended to a temporary file
// beside the target ("<path>.part-<pid>"), which is renamed over the target only by commit().
// Destroyed uncommitted (an error, a crash path), the temporary is removed: a reader never sees
// a half-written output (docs/render.md). The file sinks and every command's output (write_output)
// go through it. May block (never on a real-time thread); throws InputError naming the path
// when the file cannot be created, written or renamed. After a failed write, commit() throws
// and the target is left as it was. A device, FIFO or socket (`-o /dev/null`, a named pipe) is
// written in place, never replaced; a symbolic link stays a link (the file it names is
// replaced); an existing file keeps its permissions.
#include <cstdio>
#include <string>
#include <string_view>

namespace jali {

class StagedFile {
 public:
  explicit StagedFile(std::string path);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  void append(std::string_view text);
  // Flushes, closes and renames into place. Idempotent.
  void commit();
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::string target_path_;  // what is replaced: path_, or the file a symbolic link names
  std::string temp_path_;    // empty: a special file, written in place
  std::FILE* file_ = nullptr;
  bool committed_ = false;
  bool failed_ = false;  // a write failed: commit() throws and replaces nothing
};

}  // namespace jali
