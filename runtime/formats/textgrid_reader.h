#pragma once
// Aligned phonemes from a Praat TextGrid, as Montreal Forced Aligner writes it (long or short
// text format; UTF-8 with or without BOM, UTF-16 with BOM). Load time only; throws InputError
// "file:line: what was expected, what was found". The rules (which tiers, which notation, how
// words are matched) are in docs/phoneme-events.md, "TextGrid"; in short:
//  - phones tier: the IntervalTier named phones / phone / phonemes / phoneme / segments /
//    segment (any case; MFA's multi-speaker "<speaker> - phones" too); if no tier has such a
//    name and the file has exactly one IntervalTier, that one. Words tier: words / word,
//    optional. Point tiers and other tiers are ignored.
//  - labels: ARPAbet with stress digits, or IPA — per file: if any label is not ARPAbet but is
//    IPA, the file is IPA and every label must be IPA. "", sil, sp, spn are pauses. An unknown
//    label is an error naming it and its line.
//  - every non-pause phone must lie inside one non-empty word of the words tier (if there is
//    a words tier): otherwise the tiers do not match and the file is rejected.
#include <string>
#include <string_view>

#include "coarticulation/vocabulary/aligned_speech.h"
#include "runtime/formats/textgrid.h"

namespace jali {

// Reads, decodes (see text_decoding.h) and parses the file; messages start with `path`.
AlignedSpeech read_textgrid_file(const std::string& path);

// Parses TextGrid text already in UTF-8 (no BOM); `origin` names it in messages.
AlignedSpeech parse_textgrid(std::string_view utf8_text, const std::string& origin);

// The phoneme interpretation of an already parsed grid (parse_textgrid = structure + this).
AlignedSpeech aligned_speech_from_textgrid(const TextGrid& grid, const std::string& origin);

}  // namespace jali
