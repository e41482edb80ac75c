// Fuzz target: phoneme events as JSON lines (runtime/formats/phoneme_events_jsonl.h), from raw
// bytes through the text decoder as `--phonemes FILE` reads them. Any input either gives
// contiguous speech with finite times or throws jali::InputError naming the file.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "contiguous_speech.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_events_jsonl.h"
#include "runtime/formats/text_decoding.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const jali::AlignedSpeech s =
        jali::parse_phoneme_events_jsonl(jali::decode_text(bytes, "fuzz.jsonl").utf8, "fuzz.jsonl");
    require_contiguous(s);
  } catch (const jali::InputError& e) {
    if (std::string_view(e.what()).substr(0, 10) != "fuzz.jsonl") std::abort();
  }
  return 0;
}
