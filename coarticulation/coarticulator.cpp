#include "coarticulation/coarticulator.h"

namespace jali {

StreamingCoarticulator::StreamingCoarticulator(const ModelParams& params, const VisemeTable& table,
                                               std::size_t max_pending,
                                               std::size_t pulses_per_channel, bool preview)
    : solver_(params, table, max_pending), sampler_(params, table, pulses_per_channel) {
  if (preview)
    preview_.emplace(Preview{CoarticulationSolver(params, table, max_pending),
                             FrameSampler(params, table, pulses_per_channel), true});
}

void StreamingCoarticulator::pump() noexcept {
  for (;;) {
    const std::size_t n = solver_.drain(scratch_);
    for (std::size_t i = 0; i < n; ++i) sampler_.add(scratch_[i]);
    const std::size_t m = solver_.drain_constraints(cscratch_);
    for (std::size_t i = 0; i < m; ++i) sampler_.add(cscratch_[i]);
    if (n < scratch_.size() && m < cscratch_.size()) break;
  }
}

CoarticulationSolver::PushResult StreamingCoarticulator::push(const PhonemeEvent& e) noexcept {
  const auto r = solver_.push(e);
  if (r == CoarticulationSolver::PushResult::Accepted) pushed_end_ = e.end;
  pump();
  if (preview_) preview_->stale = true;
  return r;
}

void StreamingCoarticulator::clear_tentative() noexcept {
  if (tentative_count_ == 0) return;
  tentative_count_ = 0;
  if (preview_) preview_->stale = true;
}

void StreamingCoarticulator::add_tentative(const PhonemeEvent& e) noexcept {
  if (!preview_ || tentative_count_ == tentative_.size()) return;
  tentative_[tentative_count_++] = e;
  preview_->stale = true;
}

void StreamingCoarticulator::finish() noexcept {
  solver_.finish();
  pump();
}

void StreamingCoarticulator::reset() noexcept {
  solver_.reset();
  sampler_.reset();
  tentative_count_ = 0;
  pushed_end_ = MediaTime{-1e300};
  if (preview_) preview_->stale = true;
}

// The preview starts from what the real sampler holds now (pulses of finalized articulations
// still in reach) and adds what a finish() of a copy of the solver would finalize.
void StreamingCoarticulator::rebuild_preview() noexcept {
  Preview& p = *preview_;
  p.stale = false;
  p.sampler.assign_pulses(sampler_);
  if (!p.solver.assign_state(solver_) || p.solver.finished()) return;
  MediaTime end = pushed_end_;
  for (std::size_t i = 0; i < tentative_count_; ++i) {
    PhonemeEvent e = tentative_[i];
    if (!(e.end > end)) continue;  // already covered by final input
    if (e.start < end) e.start = end;
    if (p.solver.push(e) == CoarticulationSolver::PushResult::Accepted) end = e.end;
  }
  p.solver.finish();
  for (;;) {
    const std::size_t n = p.solver.drain(scratch_);
    for (std::size_t i = 0; i < n; ++i) p.sampler.add(scratch_[i]);
    const std::size_t m = p.solver.drain_constraints(cscratch_);
    for (std::size_t i = 0; i < m; ++i) p.sampler.add(cscratch_[i]);
    if (n < scratch_.size() && m < cscratch_.size()) break;
  }
}

bool StreamingCoarticulator::sample(MediaTime t, float ja, float li, Frame& out) noexcept {
  sampler_.sample(t, ja, li, out);
  const bool final = t <= solver_.settled_until();
  if (final || !preview_) return final;
  if (preview_->stale) rebuild_preview();
  preview_->sampler.sample(t, ja, li, out);
  return false;
}

}  // namespace jali
