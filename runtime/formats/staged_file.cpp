#include "runtime/formats/staged_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "coarticulation/vocabulary/input_error.h"

namespace jali {

StagedFile::StagedFile(std::string path)
    : path_(std::move(path)), temp_path_(path_ + ".part-" + std::to_string(::getpid())) {
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr)
    throw InputError::at(path_, 0, std::string("cannot create output file: ") + std::strerror(errno));
}

StagedFile::~StagedFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_) std::remove(temp_path_.c_str());
}

void StagedFile::append(std::string_view text) {
  if (committed_) throw InputError::at(path_, 0, "write after the output was committed");
  if (text.empty()) return;
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw InputError::at(path_, 0, std::string("cannot write output file: ") + std::strerror(errno));
}

void StagedFile::commit() {
  if (committed_) return;
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed)
    throw InputError::at(path_, 0, std::string("cannot write output file: ") + std::strerror(errno));
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0)
    throw InputError::at(path_, 0, std::string("cannot move output into place: ") + std::strerror(errno));
  committed_ = true;
}

}  // namespace jali
