#pragma once
// Per-frame CSV files, one per stream, in exactly the format of `jali render --format csv`
// (runtime/export/csv_exporter.h: header `t,ja,li,jaw,<visemes>`), written as frames arrive and
// committed atomically at close (StagedFile). Frames of streams without a file are ignored.
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "runtime/sinks/frame_sink.h"
#include "runtime/formats/staged_file.h"

namespace jali::sinks {

class CsvSink final : public FrameSink {
 public:
  // stream id -> output path. Files are created here (control thread; throws InputError).
  explicit CsvSink(const std::map<std::uint32_t, std::string>& files);

  void write(std::span<const Frame> frames) override;
  void close() override;

 private:
  std::map<std::uint32_t, std::unique_ptr<StagedFile>> files_;
};

// The CSV path of stream `index` of `count` for a user's `--csv OUT`: OUT itself for a single
// stream, else OUT with ".s<index>" before its extension ("out.csv" -> "out.s3.csv").
std::string per_stream_path(const std::string& path, std::size_t index, std::size_t count);

}  // namespace jali::sinks
