#pragma once
// The JALI viseme set (docs/model.md): 11 vowel and 10 consonant shapes. The order here is
// "table order": the order of CSV columns, JSON arrays and OSC arguments.
#include <array>
#include <cstdint>
#include <string_view>

namespace jali {

enum class Viseme : std::uint8_t {
  Ah, Aa, Eh, Ee, Ih, Schwa, Oh, U, Oo, Uh, Eu,
  R, W, JY, ShChZh, SZ, Th, FV, MBP, LNTD, GK,
  Count
};
inline constexpr int kVisemeCount = static_cast<int>(Viseme::Count);

inline constexpr std::array<std::string_view, kVisemeCount> kVisemeNames = {
    "Ah", "Aa", "Eh", "Ee", "Ih", "Schwa", "Oh", "U", "Oo", "Uh", "Eu",
    "R", "W", "JY", "ShChZh", "SZ", "Th", "FV", "MBP", "LNTD", "GK"};

constexpr std::string_view viseme_name(Viseme v) { return kVisemeNames[static_cast<int>(v)]; }

// Fixed-size per-viseme values, indexed by Viseme: never a string-keyed map on the hot path.
using VisemeWeights = std::array<float, kVisemeCount>;

}  // namespace jali
