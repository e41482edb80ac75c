#pragma once
// Turning the bytes of a text file into UTF-8 (phoneme files: TextGrid, JSON lines).
// Load time only (throws); never used on a real-time thread.
//
// Accepted: UTF-8 with or without a byte-order mark, and UTF-16 little- or big-endian with a
// byte-order mark (Praat writes UTF-16 when labels are not ASCII). Rejected with a clear
// InputError: malformed UTF-8, unpaired UTF-16 surrogates, an odd UTF-16 byte count, NUL
// characters (the usual sign of UTF-16 without a byte-order mark). Line numbers in errors are
// lines of the decoded text (1-based, "\n", "\r\n" and "\r" each end a line), so they are the
// lines a text editor shows whatever the encoding.
#include <string>
#include <string_view>

namespace jali {

enum class TextEncoding { Utf8, Utf8Bom, Utf16Le, Utf16Be };

struct DecodedText {
  std::string utf8;  // without byte-order mark
  TextEncoding encoding = TextEncoding::Utf8;
};

// `origin` names the source in error messages ("talk.TextGrid:3: ...").
DecodedText decode_text(std::string_view bytes, const std::string& origin);

// The whole file as bytes; throws InputError if it is missing, a directory or unreadable.
std::string read_file_bytes(const std::string& path);

}  // namespace jali
