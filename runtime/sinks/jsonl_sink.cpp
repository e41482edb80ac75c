#include "runtime/sinks/jsonl_sink.h"

#include <cinttypes>
#include <cstdio>

namespace jali::sinks {

namespace {
template <typename... Args>
void appendf(std::string& out, const char* format, Args... args) {
  char buf[96];
  const int n = std::snprintf(buf, sizeof buf, format, args...);
  if (n > 0) out.append(buf, static_cast<std::size_t>(n < static_cast<int>(sizeof buf) ? n : sizeof buf - 1));
}
}  // namespace

void append_frame_json(std::string& out, const Frame& f) {
  appendf(out, "{\"stream\":%" PRIu32 ",\"frame\":%" PRIu64 ",\"t\":%.6f", f.stream, f.index,
          f.t.seconds);
  appendf(out, ",\"ja\":%.6f,\"li\":%.6f,\"jaw\":%.6f,\"visemes\":{", f.ja, f.li, f.jaw);
  for (int v = 0; v < kVisemeCount; ++v) {
    if (v > 0) out += ',';
    out += '"';
    out += kVisemeNames[static_cast<std::size_t>(v)];
    appendf(out, "\":%.6f", f.visemes[static_cast<std::size_t>(v)]);
  }
  // Two calls: the three instants at 20 digits each would overflow appendf's buffer.
  appendf(out, "},\"audio_arrival_ns\":%" PRId64 ",\"emit_ns\":%" PRId64, f.audio_arrival_ns, f.emit_ns);
  appendf(out, ",\"present_ns\":%" PRId64 ",\"latency_us\":%" PRId32 "}", f.present_ns, f.latency_us);
}

JsonLinesSink::JsonLinesSink(const std::string& path) {
  if (!path.empty() && path != "-") file_ = std::make_unique<StagedFile>(path);
}

void JsonLinesSink::write(std::span<const Frame> frames) {
  text_.clear();
  for (const Frame& f : frames) {
    append_frame_json(text_, f);
    text_ += '\n';
  }
  if (file_) {
    file_->append(text_);
  } else {
    std::fwrite(text_.data(), 1, text_.size(), stdout);
    std::fflush(stdout);
  }
}

void JsonLinesSink::close() {
  if (file_) file_->commit();
}

}  // namespace jali::sinks
