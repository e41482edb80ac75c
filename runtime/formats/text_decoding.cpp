#include "runtime/formats/text_decoding.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "coarticulation/vocabulary/input_error.h"

namespace jali {

namespace {

// Counts lines the way the readers do: "\n", "\r\n" and a lone "\r" each end one line.
class LineCounter {
 public:
  void feed(char32_t c) {
    if (c == U'\n') {
      if (!after_cr_) ++line_;
      after_cr_ = false;
    } else if (c == U'\r') {
      ++line_;
      after_cr_ = true;
    } else {
      after_cr_ = false;
    }
  }
  long line() const { return line_; }

 private:
  long line_ = 1;
  bool after_cr_ = false;
};

void append_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out.push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (c >> 6)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else if (c < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (c >> 12)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (c >> 18)));
    out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

[[noreturn]] void nul_error(const std::string& origin, long line) {
  throw InputError::at(origin, line,
                       "expected text, found a NUL character (UTF-16 without a byte-order mark? "
                       "save as UTF-8, or UTF-16 with a byte-order mark)");
}

// Validates UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
void check_utf8(std::string_view s, const std::string& origin) {
  LineCounter lines;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    if (b0 < 0x80) {
      if (b0 == 0) nul_error(origin, lines.line());
      lines.feed(b0);
      ++i;
      continue;
    }
    int extra = 0;
    char32_t c = 0;
    char32_t min = 0;
    if ((b0 & 0xE0) == 0xC0) {
      extra = 1, c = b0 & 0x1F, min = 0x80;
    } else if ((b0 & 0xF0) == 0xE0) {
      extra = 2, c = b0 & 0x0F, min = 0x800;
    } else if ((b0 & 0xF8) == 0xF0) {
      extra = 3, c = b0 & 0x07, min = 0x10000;
    } else {
      extra = -1;
    }
    bool ok = extra > 0 && i + static_cast<std::size_t>(extra) < s.size();
    for (int k = 1; ok && k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((b & 0xC0) != 0x80) ok = false;
      c = (c << 6) | (b & 0x3F);
    }
    if (ok && (c < min || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF))) ok = false;
    if (!ok) {
      throw InputError::at(origin, lines.line(),
                           "expected UTF-8 or UTF-16 text, found a byte sequence that is not "
                           "valid UTF-8 (byte 0x" +
                               std::string(1, "0123456789ABCDEF"[b0 >> 4]) +
                               std::string(1, "0123456789ABCDEF"[b0 & 0xF]) + " at offset " +
                               std::to_string(i) + ")");
    }
    i += static_cast<std::size_t>(extra) + 1;
  }
}

std::string decode_utf16(std::string_view s, bool big_endian, const std::string& origin) {
  if (s.size() % 2 != 0)
    throw InputError::at(origin, 0,
                         "expected UTF-16 text (byte-order mark found), found an odd number of "
                         "bytes (" + std::to_string(s.size() + 2) + "): the file is truncated");
  std::string out;
  out.reserve(s.size() / 2 + s.size() / 8);
  LineCounter lines;
  auto unit = [&](std::size_t i) -> char32_t {
    const auto a = static_cast<unsigned char>(s[i]);
    const auto b = static_cast<unsigned char>(s[i + 1]);
    return big_endian ? static_cast<char32_t>((a << 8) | b) : static_cast<char32_t>((b << 8) | a);
  };
  for (std::size_t i = 0; i < s.size(); i += 2) {
    char32_t c = unit(i);
    if (c >= 0xD800 && c <= 0xDBFF) {
      const char32_t low = i + 2 < s.size() ? unit(i + 2) : 0;
      if (low < 0xDC00 || low > 0xDFFF)
        throw InputError::at(origin, lines.line(),
                             "expected UTF-16 text, found a high surrogate not followed by a "
                             "low surrogate");
      c = 0x10000 + ((c - 0xD800) << 10) + (low - 0xDC00);
      i += 2;
    } else if (c >= 0xDC00 && c <= 0xDFFF) {
      throw InputError::at(origin, lines.line(),
                           "expected UTF-16 text, found a low surrogate without a high one");
    }
    if (c == 0) nul_error(origin, lines.line());
    lines.feed(c);
    append_utf8(out, c);
  }
  return out;
}

}  // namespace

DecodedText decode_text(std::string_view bytes, const std::string& origin) {
  DecodedText text;
  auto starts = [&](std::string_view prefix) { return bytes.substr(0, prefix.size()) == prefix; };
  if (starts("\xEF\xBB\xBF")) {
    text.encoding = TextEncoding::Utf8Bom;
    bytes.remove_prefix(3);
  } else if (starts("\xFF\xFE")) {
    text.encoding = TextEncoding::Utf16Le;
    text.utf8 = decode_utf16(bytes.substr(2), false, origin);
    return text;
  } else if (starts("\xFE\xFF")) {
    text.encoding = TextEncoding::Utf16Be;
    text.utf8 = decode_utf16(bytes.substr(2), true, origin);
    return text;
  }
  check_utf8(bytes, origin);
  text.utf8.assign(bytes);
  return text;
}

std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError::at(path, 0, "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw InputError::at(path, 0, "expected a file, found a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::at(path, 0, "cannot open the file for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError::at(path, 0, "read error");
  return bytes;
}

}  // namespace jali
