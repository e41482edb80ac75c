#pragma once
// Streaming frame sampler: fed the solver's drained articulations and constraints, it fills
// frames at nondecreasing media times with exactly the channel values of the offline curves
// (CurveSet, to rounding), releasing pulses that can no longer matter.
//
// Real-time contract: all storage is allocated in the constructor; add / sample never allocate,
// lock or throw. A pulse that does not fit (more than `pulses_per_channel` held on one channel:
// pulses are released once sampling passes their end, so this bounds how far input may run
// ahead of sampling) is dropped and counted. A frame at t is final once every articulation and constraint
// the solver will drain with start - lead <= t has been added: sample only t <= the solver's
// settled_until() (StreamingCoarticulator does this bookkeeping).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coarticulation/articulation.h"
#include "coarticulation/vocabulary/frame.h"
#include "coarticulation/model_params.h"
#include "coarticulation/motion_curve.h"
#include "coarticulation/viseme_table.h"

namespace jali {

class FrameSampler {
 public:
  FrameSampler(const ModelParams& params, const VisemeTable& table,
               std::size_t pulses_per_channel = 64);

  void add(const Articulation& a) noexcept;
  void add(const Constraint& c) noexcept;
  // t nondecreasing across calls. Fills out.t, ja, li, jaw, visemes.
  void sample(MediaTime t, float ja, float li, Frame& out) noexcept;
  void reset() noexcept;
  // Hold exactly the pulses `other` holds now (made with the same parameters and table). Pulses
  // beyond this sampler's capacity are dropped and counted. No allocation.
  void assign_pulses(const FrameSampler& other) noexcept;

  std::uint64_t dropped() const noexcept { return dropped_; }
  std::size_t active() const noexcept;  // pulses held now

 private:
  void put(int channel, const Pulse& p) noexcept;
  Pulse* pulses_of(int channel) noexcept { return pool_.data() + static_cast<std::size_t>(channel) * per_channel_; }
  const Pulse* pulses_of(int channel) const noexcept {
    return pool_.data() + static_cast<std::size_t>(channel) * per_channel_;
  }

  ModelParams params_;
  VisemeTable table_;
  // Every frame reads each channel's count: the counts sit together (two cache lines), and one
  // pool holds the pulses, channel ch's at [ch * per_channel_, ch * per_channel_ + sizes_[ch]).
  std::array<std::uint32_t, kChannelCount> sizes_{};
  std::size_t per_channel_ = 0;
  std::vector<Pulse> pool_;  // sized at construction
  std::uint64_t dropped_ = 0;
};

}  // namespace jali
