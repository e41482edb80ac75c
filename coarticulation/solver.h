#pragma once
// The incremental co-articulation solver: paper §4.2 (4 constraints, 3 conventions, 9 habits)
// with Fig. 10 (Appendix A) as the reference algorithm; every reading of the pseudocode that
// needed a decision is in docs/model.md.
//
// Incremental by construction: push() phoneme events in time order; the solver finalizes an
// articulation as soon as its context (neighbours, word end, the end of a run of duplicates) is
// known, and drain() hands finalized ones out. The offline render is the same solver fed a whole
// file and finish()ed, so streaming and offline output are identical for any chunking.
//
// Real-time contract: the constructor allocates every buffer (and validates the parameters,
// throwing std::invalid_argument); push / finish / drain / settled_until never allocate, lock or
// throw. One thread owns a solver (no internal synchronisation).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "coarticulation/articulation.h"
#include "coarticulation/model_params.h"
#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/viseme_table.h"

namespace jali {

class CoarticulationSolver {
 public:
  // max_pending: events held while their context is unknown (a word longer than that cannot be
  // resolved: its events are refused with Full). At least 32.
  CoarticulationSolver(const ModelParams& params, const VisemeTable& table,
                       std::size_t max_pending = 256);

  enum class PushResult {
    Accepted,
    OutOfOrder,   // starts before the previous event started
    Overlapping,  // starts before the previous event ended
    Invalid,      // unknown phoneme or stress, non-finite times, end < start, or after finish()
    Full,         // max_pending events already wait for context (or output is not drained)
  };
  // Events in time order; a refused event is counted and otherwise ignored.
  PushResult push(const PhonemeEvent& e) noexcept;
  // End of input: finalizes everything pending. Later pushes are Invalid until reset().
  void finish() noexcept;
  // Forget everything (keeps the buffers and the counters' storage; counters are zeroed).
  void reset() noexcept;
  // Become a copy of `other`'s input and output state, for a what-if finish() (the streaming
  // preview of frames whose context is still unknown). Both must have been made with the same
  // parameters, table and max_pending (false, and nothing changes, when the buffers differ).
  // Copies into the buffers this solver already has: no allocation.
  bool assign_state(const CoarticulationSolver& other) noexcept;

  // Finalized articulations (ARTICULATE calls), in order of finalization; returns how many were
  // written. Call until it returns less than out.size() to empty the queue.
  std::size_t drain(std::span<Articulation> out) noexcept;
  // Finalized constraints (close_jaw / ensure_lips_close / ensure_lowerlip_close), in phoneme order.
  std::size_t drain_constraints(std::span<Constraint> out) noexcept;

  // No articulation drained later will have start - onset < this, and no constraint drained
  // later will have start - ramp_in < this: frames at t <= settled_until() are final.
  // -infinity before the first event; +infinity after finish() once everything is drained.
  MediaTime settled_until() const noexcept;

  struct Counters {
    std::uint64_t accepted = 0;
    std::uint64_t out_of_order = 0;
    std::uint64_t overlapping = 0;
    std::uint64_t invalid = 0;
    std::uint64_t full = 0;
  };
  const Counters& counters() const noexcept { return counters_; }
  bool finished() const noexcept { return finished_; }
  const ModelParams& params() const noexcept { return params_; }
  const VisemeTable& table() const noexcept { return table_; }

  // How far a lip-shape target search looks along a word (phonemes), either way.
  static constexpr std::uint32_t kMaxSearch = 12;

 private:
  enum class Search { Found, None, NeedMore };
  struct Run {
    bool open = false;
    Articulation a;
  };

  const PhonemeEvent& ev(std::uint32_t i) const { return events_[i % events_.size()]; }
  // The oldest event still read: resolving event i looks back up to kMaxSearch events (and one
  // more for its predecessor), so older ones may be overwritten.
  std::uint32_t first_live_event() const noexcept { return resolved_ > kMaxSearch + 1 ? resolved_ - kMaxSearch - 1 : 0; }
  bool has(std::uint32_t i) const { return i < count_; }
  bool pause(std::uint32_t i) const;
  bool word_break(std::uint32_t a, std::uint32_t b) const;  // between adjacent events a, a+1
  float power(std::uint32_t i) const;
  bool jaw_closes(std::uint32_t i) const;  // close_jaw(Pi) of Fig. 10 (needs i+1 if any)
  bool lip_target_ok(std::uint32_t i, std::uint32_t j) const;
  Search lip_target(std::uint32_t i, std::uint32_t& target) const;

  MediaTime compute_settled_until() const noexcept;
  void advance() noexcept;
  bool resolve(std::uint32_t i) noexcept;
  void insert(const Articulation& seg) noexcept;
  void finalize_runs(bool all, std::uint32_t resolved) noexcept;
  void emit(const Articulation& a) noexcept;
  void emit(const Constraint& c) noexcept;
  void constraints_for(std::uint32_t i) noexcept;
  bool output_has_room() const noexcept;

  ModelParams params_;
  VisemeTable table_;
  std::array<bool, kVisemeCount> lips_shut_{};     // visemes of bilabials (constraint 4)
  std::array<bool, kVisemeCount> lips_closing_{};  // visemes of bilabials and labiodentals
  double max_lead_ = 0.0;

  std::vector<PhonemeEvent> events_;  // ring, indexed by absolute event number
  std::uint32_t count_ = 0;           // events accepted so far
  std::uint32_t resolved_ = 0;        // events whose segments and constraints are emitted
  bool finished_ = false;

  std::array<Run, kVisemeCount> runs_{};

  std::vector<Articulation> out_;  // ring
  std::size_t out_head_ = 0, out_size_ = 0;
  std::vector<Constraint> cout_;   // ring
  std::size_t cout_head_ = 0, cout_size_ = 0;

  Counters counters_;
  // settled_until(), until the next call that can change it (every non-const public one).
  mutable MediaTime settled_{};
  mutable bool settled_known_ = false;
};

}  // namespace jali
