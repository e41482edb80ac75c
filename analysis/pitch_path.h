#pragma once
// The pitch path through the candidates of successive frames: Praat's Viterbi
// (fon/Pitch.cpp, Pitch_pathFinder; Boersma 1993 eq. 27), with the same local strengths
// and transition costs, but decided with a fixed lag so it can stream: when frame k
// arrives, frame k - lookahead is decided by backtracking from the best state of frame k.
// With lookahead >= the length over which Praat's paths merge, the result equals Praat's
// whole-sound path; flush() decides the remaining frames from the last frame, as Praat.
// Sized at construction; push/flush are noexcept and never allocate.
#include <array>
#include <cstdint>
#include <vector>

#include "pitch_candidates.h"

namespace jali::analysis {

struct PitchPathConfig {
  double ceiling_hz = 600.0;
  double silence_threshold = 0.03;
  double voicing_threshold = 0.45;
  double octave_cost = 0.01;
  double octave_jump_cost = 0.35;
  double voiced_unvoiced_cost = 0.14;
  double time_step = 0.01;  // s; Praat scales both transition costs by 0.01 / time_step
  int lookahead = 10;       // frames
};

struct PitchDecision {
  std::int64_t frame = -1;
  int candidate = 0;  // index into that frame's PitchCandidates (0 = unvoiced)
  double f0_hz = 0.0;
  bool voiced = false;
};

class PitchPath {
 public:
  PitchPath() = default;
  explicit PitchPath(const PitchPathConfig& config);

  // Adds the next frame. `intensity` = local peak / global peak, clipped to 1.
  // Returns true and fills `decided` when a frame became final.
  bool push(const PitchCandidates& candidates, double intensity, PitchDecision& decided) noexcept;
  // Decides the next undecided frame from the end of the path; false when none is left.
  bool flush(PitchDecision& decided) noexcept;

 private:
  // What the path keeps of a frame: its candidates' frequencies and their best scores.
  struct Node {
    int count = 0;
    double frequency[kMaxPitchCandidates];
    double delta[kMaxPitchCandidates];
  };
  using BackPointers = std::array<std::uint8_t, kMaxPitchCandidates>;  // psi: best predecessor
  static_assert(kMaxPitchCandidates <= 256, "a back-pointer is one byte");
  std::size_t slot(std::int64_t k) const noexcept { return static_cast<std::size_t>(k) & (nodes_.size() - 1); }
  PitchDecision decide(std::int64_t k) noexcept;
  bool voiced(double f) const noexcept { return f > 0.0 && f < config_.ceiling_hz; }

  PitchPathConfig config_;
  double jump_cost_ = 0.0, vuv_cost_ = 0.0;
  // Rings of a power-of-two size. The back-pointers sit apart from the nodes, a row of bytes
  // each: decide() walks back through `lookahead` of them on a stream's cold state, and reads
  // a few cache lines instead of one per frame.
  std::vector<Node> nodes_;
  std::vector<BackPointers> psi_;
  std::int64_t pushed_ = 0;   // frames pushed
  std::int64_t decided_ = 0;  // frames decided
};

}  // namespace jali::analysis
