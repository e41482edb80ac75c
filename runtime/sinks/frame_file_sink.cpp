#include "runtime/sinks/frame_file_sink.h"

#include <map>

#include "runtime/sinks/csv_sink.h"
#include "runtime/sinks/jsonl_sink.h"
#include "runtime/sinks/memory_sink.h"

namespace jali::sinks {

std::unique_ptr<FrameSink> make_frame_file_sink(const std::string& csv_path, const std::string& jsonl_path,
                                                std::span<const std::uint32_t> streams) {
  if (!csv_path.empty()) {
    std::map<std::uint32_t, std::string> files;
    for (std::size_t i = 0; i < streams.size(); ++i)
      files[streams[i]] = per_stream_path(csv_path, i, streams.size());
    return std::make_unique<CsvSink>(files);
  }
  if (!jsonl_path.empty()) return std::make_unique<JsonLinesSink>(jsonl_path);
  return std::make_unique<MemorySink>(false);
}

}  // namespace jali::sinks
