#pragma once
// Per-frame table: header `t,ja,li,jaw,<viseme names in table order>`, one row per frame.
// CSV separates the columns with commas, TSV with tabs (same columns, same header).
// `jaw` (the jaw opening the frame's visemes and JA give) is a column of ours beyond the JALI set's
// `t,ja,li,<visemes>`: docs/render.md says why.
#include <span>
#include <string>

#include "coarticulation/vocabulary/frame.h"

namespace jali {

std::string frames_to_csv(std::span<const Frame> frames);
std::string frames_to_tsv(std::span<const Frame> frames);

}  // namespace jali
