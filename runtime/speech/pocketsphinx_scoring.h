#pragma once
// How well a phoneme source (the recognizer, the aligner) matches ground truth: phone error
// rate, frame-level viseme accuracy (our 21 visemes and Rhubarb Lip Sync's 9 mouth shapes) and
// boundary error. Used by the speech tests and any benchmark that reports accuracy; no I/O.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/viseme_table.h"
#include "coarticulation/vocabulary/aligned_speech.h"

namespace jali::speech {

// Rhubarb Lip Sync's mouth shapes (A-F basic, G H X extended), the de-facto standard set of 2D
// animation that the issue asks accuracy in.
enum class RhubarbShape : std::uint8_t { A, B, C, D, E, F, G, H, X, Count };
inline constexpr int kRhubarbShapeCount = static_cast<int>(RhubarbShape::Count);
inline constexpr std::array<std::string_view, kRhubarbShapeCount> kRhubarbShapeNames = {
    "A", "B", "C", "D", "E", "F", "G", "H", "X"};

// Phoneme -> Rhubarb shape, from the shape meanings Rhubarb documents (DanielSWolf/
// rhubarb-lip-sync, README.adoc, "Mouth shapes"): A closed mouth for P B M; B slightly open
// mouth, clenched teeth, for most consonants (K S T ...) and the EE of "bee"; C open mouth for
// EH (men) and AE (bat); D wide open for AA (father); E slightly rounded for AO (off) and ER
// (bird); F puckered lips for UW (you), OW (show), W (way); G upper teeth on lower lip for F V;
// H tongue raised behind the upper teeth for long L; X idle, for pauses.
// h has no shape of its own (it takes its neighbours', like our viseme table says): frame
// labelling resolves it, see frame_rhubarb_shapes(). Table indexed by Phoneme.
RhubarbShape rhubarb_shape(Phoneme p);
constexpr std::string_view rhubarb_shape_name(RhubarbShape s) { return kRhubarbShapeNames[static_cast<int>(s)]; }

// The phone string of a segmentation: pauses left out, each phoneme as the ARPAbet symbol
// without stress (AH0 and AH1 are both "AH"; IX is "IH").
std::vector<std::string> phone_string(const AlignedSpeech& speech);

struct EditCounts {
  std::size_t substitutions = 0;
  std::size_t deletions = 0;
  std::size_t insertions = 0;
  std::size_t reference = 0;  // length of the reference string
  // (S + D + I) / N; 0 for an empty reference and hypothesis, 1 per insertion otherwise.
  double rate() const;
};
// Levenshtein alignment of two phone strings (unit costs).
EditCounts edit_distance(std::span<const std::string> reference, std::span<const std::string> hypothesis);

// Frame labels at the centres of `frame_seconds` frames from 0 to speech.duration. The label is
// the viseme of the phoneme covering the centre (table.viseme), kVisemeCount for pauses (a
// "rest" class) and for time not covered; a phoneme whose shape is Neighbours (h) takes the
// label of the next phoneme in the sequence that has its own shape (the previous one when it
// is last before a pause or the end).
std::vector<int> frame_visemes(const AlignedSpeech& speech, const VisemeTable& table, double frame_seconds);
std::vector<RhubarbShape> frame_rhubarb_shapes(const AlignedSpeech& speech, double frame_seconds);

// Fraction of frames with equal labels over the reference's frames (the shorter is padded with
// the rest label). 1 for two empty sequences.
double frame_agreement(std::span<const int> reference, std::span<const int> hypothesis);
double frame_agreement(std::span<const RhubarbShape> reference, std::span<const RhubarbShape> hypothesis);

// The q-quantile (0..1) of `values` by linear interpolation between order statistics; NaN when
// empty. Takes a copy (sorts it).
double quantile(std::vector<double> values, double q);

}  // namespace jali::speech
