#pragma once
// Cloud TTS viseme classes -> one representative phoneme of ours each.
// A viseme event names a class of phonemes that look alike, not a phoneme; the JALI model needs
// phonemes (classes, onsets, co-articulation rules), so each class is played as the phoneme
// that stands for it: the one the vendor lists first, unless another member is what the JALI
// viseme table (docs/model.md) would show for most of the class. docs/tts.md has the tables with
// the reasons. Data, not logic: edit a row, not the relay code.
#include <array>
#include <string_view>

#include "coarticulation/vocabulary/phoneme.h"

namespace jali::cloud_tts {

// Azure Speech viseme ids 0..21 for en-US. Classes: Microsoft Speech API SPVISEMES ("based on the
// Disney 13 visemes"; learn.microsoft.com/previous-versions/windows/desktop/ee431873) and the
// Azure docs' en-US IPA -> viseme id table ("how-to-speech-synthesis-viseme", "Map phonemes to
// visemes"), which uses the same 22 ids.
struct AzureVisemeRow {
  int id;
  Phoneme phoneme;
  std::string_view members;  // the class as the vendor lists it (ARPAbet)
};
inline constexpr std::array<AzureVisemeRow, 22> kAzureVisemes{{
    {0, Phoneme::Silence, "silence"},
    {1, Phoneme::AX, "ae ax ah"},     // schwa: the mid-open neutral vowel of the class (Ah)
    {2, Phoneme::AA, "aa"},
    {3, Phoneme::AO, "ao"},
    {4, Phoneme::EH, "ey eh uh"},     // two of three are Eh on the JALI table
    {5, Phoneme::ER, "er"},
    {6, Phoneme::IY, "y iy ih ix"},   // the vowel, not the glide: the class is mostly vowels
    {7, Phoneme::UW, "w uw"},         // lip-heavy either way
    {8, Phoneme::OW, "ow"},
    {9, Phoneme::AW, "aw"},
    {10, Phoneme::OY, "oy"},
    {11, Phoneme::AY, "ay"},
    {12, Phoneme::h, "h"},
    {13, Phoneme::r, "r"},
    {14, Phoneme::l, "l"},
    {15, Phoneme::s, "s z"},
    {16, Phoneme::S, "sh ch jh zh"},
    {17, Phoneme::T, "th dh"},
    {18, Phoneme::f, "f v"},
    {19, Phoneme::t, "d t n"},
    {20, Phoneme::k, "k g ng"},
    {21, Phoneme::p, "p b m"},        // bilabial: closes the lips (constraint 1)
}};

// Amazon Polly en-US viseme values. Classes: Amazon Polly Developer Guide, "English (US)
// (en-US)" phoneme/viseme table (docs.aws.amazon.com/polly/latest/dg/ph-table-english-us.html).
struct PollyVisemeRow {
  std::string_view value;  // case-sensitive: "e" and "E", "o" and "O" differ
  Phoneme phoneme;
  std::string_view members;  // IPA, as the guide lists them
};
inline constexpr std::array<PollyVisemeRow, 18> kPollyVisemes{{
    {"sil", Phoneme::Silence, "silence"},
    {"p", Phoneme::p, "b m p"},
    {"t", Phoneme::t, "d n t"},
    {"S", Phoneme::S, "dʒ ʃ tʃ ʒ"},
    {"T", Phoneme::T, "ð θ"},
    {"f", Phoneme::f, "f v"},
    {"k", Phoneme::k, "ɡ h k ŋ"},
    {"i", Phoneme::IY, "j i ɪ"},
    {"r", Phoneme::r, "ɹ"},
    {"s", Phoneme::s, "s z"},
    {"u", Phoneme::UW, "w u ʊ"},
    {"l", Phoneme::l, "l"},
    {"@", Phoneme::AX, "ə ɚ"},
    {"a", Phoneme::AA, "æ aɪ aʊ ɑ"},  // open jaw: Ah on the JALI table for three of four
    {"e", Phoneme::EY, "eɪ"},
    {"E", Phoneme::EH, "ɛ ɝ ʌ"},
    {"o", Phoneme::OW, "oʊ"},
    {"O", Phoneme::AO, "ɔ ɔɪ"},
}};

}  // namespace jali::cloud_tts
