#include "runtime/formats/staged_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "coarticulation/vocabulary/input_error.h"

namespace jali {

namespace {

// A path that exists and is not a regular file: a device (/dev/null, /dev/stdout), a FIFO or a
// socket. Renaming a temporary over it would replace the device node with a plain file.
bool is_special_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

// The file a symbolic link names (so the link stays a link); the path itself otherwise.
std::string resolved(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
  std::error_code ec;
  const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : target.string();
}

}  // namespace

StagedFile::StagedFile(std::string path) : path_(std::move(path)) {
  // Special files are written in place: nothing can be staged beside them, and a reader of a
  // pipe sees the bytes as they come anyway.
  if (is_special_file(path_)) {
    file_ = std::fopen(path_.c_str(), "wb");
  } else {
    target_path_ = resolved(path_);
    temp_path_ = target_path_ + ".part-" + std::to_string(::getpid());
    file_ = std::fopen(temp_path_.c_str(), "wb");
    // An existing file keeps its permissions (a private 0600 file stays private).
    struct stat st {};
    if (file_ != nullptr && ::stat(target_path_.c_str(), &st) == 0 && S_ISREG(st.st_mode))
      ::fchmod(::fileno(file_), st.st_mode & 07777);
  }
  if (file_ == nullptr)
    throw InputError::at(path_, 0, std::string("cannot create output file: ") + std::strerror(errno));
}

StagedFile::~StagedFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_ && !temp_path_.empty()) std::remove(temp_path_.c_str());
}

void StagedFile::append(std::string_view text) {
  if (committed_) throw InputError::at(path_, 0, "write after the output was committed");
  if (failed_) throw InputError::at(path_, 0, "write after a failed write");
  if (text.empty()) return;
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    failed_ = true;  // commit() will refuse: the old file is kept, never a truncated one
    throw InputError::at(path_, 0, std::string("cannot write output file: ") + std::strerror(errno));
  }
}

void StagedFile::commit() {
  if (committed_) return;
  if (failed_) {
    std::fclose(file_);
    file_ = nullptr;
    throw InputError::at(path_, 0, "not written: an earlier write failed (the previous file, if any, is unchanged)");
  }
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed)
    throw InputError::at(path_, 0, std::string("cannot write output file: ") + std::strerror(errno));
  if (!temp_path_.empty() && std::rename(temp_path_.c_str(), target_path_.c_str()) != 0)
    throw InputError::at(path_, 0, std::string("cannot move output into place: ") + std::strerror(errno));
  committed_ = true;
}

}  // namespace jali
