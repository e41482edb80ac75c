#include "runtime/formats/phoneme_file.h"

#include <filesystem>

#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_events_jsonl.h"
#include "runtime/formats/text_decoding.h"
#include "runtime/formats/textgrid_reader.h"

namespace jali {

namespace {

enum class Kind { TextGrid, JsonLines, Unknown };

Kind kind_by_content(std::string_view text) {
  const std::size_t at = text.find_first_not_of(" \t\r\n");
  if (at == std::string_view::npos) return Kind::Unknown;
  text.remove_prefix(at);
  if (text.rfind("File type", 0) == 0) return Kind::TextGrid;
  if (text.front() == '{' || text.front() == '#') return Kind::JsonLines;
  return Kind::Unknown;
}

Kind kind_by_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (ext == ".textgrid") return Kind::TextGrid;
  if (ext == ".jsonl" || ext == ".ndjson" || ext == ".json") return Kind::JsonLines;
  return Kind::Unknown;
}

}  // namespace

AlignedSpeech read_phoneme_file(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  if (bytes.rfind("ooBinaryFile", 0) == 0) return read_textgrid_file(path);  // its own message
  const std::string text = decode_text(bytes, path).utf8;
  Kind kind = kind_by_content(text);
  if (kind == Kind::Unknown) kind = kind_by_extension(path);
  switch (kind) {
    case Kind::TextGrid: return parse_textgrid(text, path);
    case Kind::JsonLines: return parse_phoneme_events_jsonl(text, path);
    case Kind::Unknown: break;
  }
  throw InputError::at(path, 0,
                       text.find_first_not_of(" \t\r\n") == std::string::npos
                           ? "expected a Praat TextGrid or JSON lines of phoneme events, found an "
                             "empty file"
                           : "expected a Praat TextGrid (starting 'File type = \"ooTextFile\"') or "
                             "JSON lines of phoneme events (one {...} object a line), found "
                             "neither");
}

}  // namespace jali
