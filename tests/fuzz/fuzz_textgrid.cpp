// Fuzz target: Praat TextGrids (runtime/formats/textgrid_reader.h), from raw bytes through the
// text decoder (UTF-8, UTF-16 with or without BOM) as `--phonemes FILE` reads them. Any input
// either gives contiguous speech with finite times or throws jali::InputError naming the file.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "contiguous_speech.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/text_decoding.h"
#include "runtime/formats/textgrid_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const jali::AlignedSpeech s =
        jali::parse_textgrid(jali::decode_text(bytes, "fuzz.TextGrid").utf8, "fuzz.TextGrid");
    require_contiguous(s);
  } catch (const jali::InputError& e) {
    if (std::string_view(e.what()).substr(0, 13) != "fuzz.TextGrid") std::abort();
  }
  return 0;
}
