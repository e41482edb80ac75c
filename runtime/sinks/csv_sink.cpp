#include "runtime/sinks/csv_sink.h"

#include <string_view>

#include "runtime/formats/csv_exporter.h"

namespace jali::sinks {

CsvSink::CsvSink(const std::map<std::uint32_t, std::string>& files) {
  const std::string header = frames_to_csv({});
  for (const auto& [stream, path] : files) {
    auto file = std::make_unique<StagedFile>(path);
    file->append(header);
    files_.emplace(stream, std::move(file));
  }
}

void CsvSink::write(std::span<const Frame> frames) {
  // Rows are formatted by the offline exporter itself (so stream and render agree to the
  // character); its header line is dropped here, it was written once at open.
  std::size_t i = 0;
  while (i < frames.size()) {
    std::size_t j = i + 1;
    while (j < frames.size() && frames[j].stream == frames[i].stream) ++j;
    auto it = files_.find(frames[i].stream);
    if (it != files_.end()) {
      const std::string text = frames_to_csv(frames.subspan(i, j - i));
      const std::string_view rows = std::string_view(text).substr(text.find('\n') + 1);
      it->second->append(rows);
    }
    i = j;
  }
}

void CsvSink::close() {
  for (auto& [stream, file] : files_) file->commit();
}

std::string per_stream_path(const std::string& path, std::size_t index, std::size_t count) {
  if (count <= 1) return path;
  const std::string tag = ".s" + std::to_string(index);
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) || dot == 0 ||
      (slash != std::string::npos && dot == slash + 1))
    return path + tag;
  return path.substr(0, dot) + tag + path.substr(dot);
}

}  // namespace jali::sinks
