#pragma once
// The offline render as one JSON document:
//   visemes        viseme names in table order
//   articulations  [{viseme, phoneme, power 0..1, start, end, onset, offset}] (seconds)
//   curves         {<viseme>|ja|li: [[t, value, slope_in, slope_out], ...]}: the sparse keys
//                  (cubic Hermite between keys; slopes in value per second, 0 = flat)
//   frames         with_frames: {t: [...], ja: [...], li: [...], jaw: [...], visemes: [[...], ...]}
//   summary        counts (keys per second of speech, ...), hf_band_hz [low, high] (the band of
//                  the high-frequency intensity JA/LI used; null when not from the audio)
#include <string>

namespace jali {

struct RenderResult;

std::string render_to_json(const RenderResult& result, bool with_frames);

}  // namespace jali
