#pragma once
// The frame file a command's `--csv OUT` / `--jsonl OUT` asks for: CSV files, one per stream
// (per_stream_path), or one JSON lines file for all streams ('-' = stdout), or, with neither, a
// MemorySink that keeps no frames (the engine's statistics are then the only output).
// Control thread, before the engine starts; throws InputError when a file cannot be created.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "runtime/sinks/frame_sink.h"

namespace jali::sinks {

// `streams`: the engine's stream ids, in the order their CSV files are numbered. `csv_path`
// wins over `jsonl_path` (the commands refuse both at once).
std::unique_ptr<FrameSink> make_frame_file_sink(const std::string& csv_path, const std::string& jsonl_path,
                                                std::span<const std::uint32_t> streams);

}  // namespace jali::sinks
