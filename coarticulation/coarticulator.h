#pragma once
// One solver and one frame sampler wired together: the driver both the live engine and the
// offline render use (one solver, two drivers). push() feeds the solver and moves
// everything it finalizes into the sampler; sample() reports whether the frame is final.
// Same real-time contract as its parts: allocation only in the constructor.
//
// Preview (streaming with a short look-ahead): a frame after settled_until() is provisional,
// and the sampler alone knows only the articulations whose context is complete, so a vowel
// whose next-but-one phoneme has not arrived would show nothing at all. With `preview` on, a
// provisional frame is sampled instead from a what-if copy of the solver that was told the
// input ends here: every phoneme known so far contributes its articulation as if it were the
// last one. The copy is remade (buffers reused, no allocation) only after a push. Later input
// may still change those frames (they stay provisional); final frames are unaffected.
//
// Tentative phonemes (a recognizer's tail that is heard but not yet stable, the last one still
// open): shown by the preview only, after the pushed input, as if they were its end; the next
// set replaces them. They let a provisional frame show a phoneme from the moment it is heard,
// long before its end (and its final event) is known. Final frames never see them.
#include <array>
#include <span>
#include <optional>

#include "coarticulation/frame_sampler.h"
#include "coarticulation/solver.h"

namespace jali {

class StreamingCoarticulator {
 public:
  // pulses_per_channel bounds how far input may run ahead of sampling (FrameSampler).
  StreamingCoarticulator(const ModelParams& params, const VisemeTable& table,
                         std::size_t max_pending = 256, std::size_t pulses_per_channel = 256,
                         bool preview = false);

  CoarticulationSolver::PushResult push(const PhonemeEvent& e) noexcept;
  // Replaces the tentative phonemes (at most kMaxTentative kept, in time order). Those that end
  // before the pushed input does are left out when the preview is made, and one that straddles
  // its end is shown from there. Ignored without preview.
  void clear_tentative() noexcept;
  void add_tentative(const PhonemeEvent& e) noexcept;
  std::size_t tentative_count() const noexcept { return tentative_count_; }
  static constexpr std::size_t kMaxTentative = 16;

  void finish() noexcept;
  void reset() noexcept;

  // Frames at t <= settled_until() are final (equal to the offline render).
  MediaTime settled_until() const noexcept { return solver_.settled_until(); }
  // t nondecreasing. Returns t <= settled_until(): false means later input may still change it
  // (with preview on, such a frame shows every phoneme known so far).
  bool sample(MediaTime t, float ja, float li, Frame& out) noexcept;

  const CoarticulationSolver& solver() const noexcept { return solver_; }
  const FrameSampler& sampler() const noexcept { return sampler_; }

 private:
  void pump() noexcept;
  void rebuild_preview() noexcept;

  CoarticulationSolver solver_;
  FrameSampler sampler_;
  struct Preview {
    CoarticulationSolver solver;
    FrameSampler sampler;
    bool stale = true;  // a push happened since it was made
  };
  std::optional<Preview> preview_;
  std::array<PhonemeEvent, kMaxTentative> tentative_{};
  std::size_t tentative_count_ = 0;
  MediaTime pushed_end_{-1e300};  // end of the last accepted push
  std::array<Articulation, 32> scratch_{};
  std::array<Constraint, 32> cscratch_{};
};

}  // namespace jali
