#include "coarticulation/solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "coarticulation/vocabulary/phoneme_classes.h"

namespace jali {

namespace {
constexpr double kMinRamp = 1e-3;  // seconds: keeps every curve continuous (no zero-length ramp)
constexpr double kTimeEps = 1e-9;  // seconds: tolerance for "starts before the previous ended"
}  // namespace

CoarticulationSolver::CoarticulationSolver(const ModelParams& params, const VisemeTable& table,
                                           std::size_t max_pending)
    : params_(params), table_(table) {
  params_.validate();
  if (max_pending < 32) throw std::invalid_argument("max_pending must be at least 32");
  // Events kept behind the first unresolved one, for backward searches and neighbours.
  events_.resize(max_pending + kMaxSearch + 2);
  // Worst case per resolved event: kVisemeCount finalized runs and 3 constraints.
  out_.resize(2 * max_pending + 4 * kVisemeCount);
  cout_.resize(3 * max_pending + 8);
  for (int i = 0; i < kPhonemeCount; ++i) {
    const auto p = static_cast<Phoneme>(i);
    if (table_.shape(p) != PhonemeShape::Own) continue;
    const auto v = static_cast<std::size_t>(table_.viseme(p));
    if (is(p, kBilabial)) lips_shut_[v] = true;
    if (is(p, kBilabial | kLabiodental)) lips_closing_[v] = true;
  }
  max_lead_ = std::max(params_.max_onset(), params_.constraint_ramp);
}

void CoarticulationSolver::reset() noexcept {
  settled_known_ = false;
  count_ = 0;
  resolved_ = 0;
  finished_ = false;
  for (auto& r : runs_) r.open = false;
  out_head_ = out_size_ = 0;
  cout_head_ = cout_size_ = 0;
  counters_ = Counters{};
}

bool CoarticulationSolver::assign_state(const CoarticulationSolver& other) noexcept {
  settled_known_ = false;
  if (events_.size() != other.events_.size() || out_.size() != other.out_.size() ||
      cout_.size() != other.cout_.size())
    return false;
  // Only the events the solver can still read (first_live_event() on): a few dozen of the
  // ring's max_pending, copied for every preview rebuild.
  for (std::uint32_t i = other.first_live_event(); i < other.count_; ++i)
    events_[i % events_.size()] = other.events_[i % events_.size()];
  count_ = other.count_;
  resolved_ = other.resolved_;
  finished_ = other.finished_;
  runs_ = other.runs_;
  // Only the queued (not yet drained) entries of the output rings matter.
  out_head_ = other.out_head_;
  out_size_ = other.out_size_;
  for (std::size_t i = 0; i < out_size_; ++i) {
    const std::size_t at = (out_head_ + i) % out_.size();
    out_[at] = other.out_[at];
  }
  cout_head_ = other.cout_head_;
  cout_size_ = other.cout_size_;
  for (std::size_t i = 0; i < cout_size_; ++i) {
    const std::size_t at = (cout_head_ + i) % cout_.size();
    cout_[at] = other.cout_[at];
  }
  counters_ = other.counters_;
  return true;
}

CoarticulationSolver::PushResult CoarticulationSolver::push(const PhonemeEvent& e) noexcept {
  settled_known_ = false;
  const bool valid = static_cast<int>(e.phoneme) < kPhonemeCount &&
                     static_cast<int>(e.stress) <= 2 && std::isfinite(e.start.seconds) &&
                     std::isfinite(e.end.seconds) && e.end >= e.start && !finished_;
  if (!valid) {
    ++counters_.invalid;
    return PushResult::Invalid;
  }
  if (count_ > 0) {
    const PhonemeEvent& last = ev(count_ - 1);
    if (e.start < last.start) {
      ++counters_.out_of_order;
      return PushResult::OutOfOrder;
    }
    if (e.start.seconds < last.end.seconds - kTimeEps) {
      ++counters_.overlapping;
      return PushResult::Overlapping;
    }
  }
  if (count_ - first_live_event() >= events_.size() || count_ == std::numeric_limits<std::uint32_t>::max()) {
    ++counters_.full;
    return PushResult::Full;
  }
  events_[count_ % events_.size()] = e;
  ++count_;
  ++counters_.accepted;
  advance();
  return PushResult::Accepted;
}

void CoarticulationSolver::finish() noexcept {
  settled_known_ = false;
  finished_ = true;
  advance();
}

// ---- context queries ----------------------------------------------------------------------

bool CoarticulationSolver::pause(std::uint32_t i) const {
  const Phoneme p = ev(i).phoneme;
  return is(p, kPause) || table_.shape(p) == PhonemeShape::None;
}

bool CoarticulationSolver::word_break(std::uint32_t a, std::uint32_t b) const {
  const PhonemeEvent& x = ev(a);
  const PhonemeEvent& y = ev(b);
  return pause(a) || pause(b) || x.word_last || y.word_first || x.word != y.word;
}

float CoarticulationSolver::power(std::uint32_t i) const {
  // §4.2 "Amplitude": a lexically stressed vowel is high; every phoneme of a de-stressed word is
  // low, except its stressed vowel, which is normal; everything else is normal.
  const PhonemeEvent& e = ev(i);
  const bool stressed =
      is(e.phoneme, kVowel) && (e.stress == Stress::Primary ||
                                (e.stress == Stress::Secondary && params_.secondary_stress_is_high));
  if (e.destressed_word) return stressed ? params_.power_normal : params_.power_destressed;
  return stressed ? params_.power_stressed : params_.power_normal;
}

// Can phoneme j lend its lip shape to phoneme i (habits 5, 8)? Constraint 4: a non-nasal
// phoneme must open the lips, so it never borrows the closed lips of a bilabial.
bool CoarticulationSolver::lip_target_ok(std::uint32_t i, std::uint32_t j) const {
  const Phoneme pj = ev(j).phoneme;
  if (pause(j) || !table_.has_lip_shape(pj)) return false;
  const bool nasal = is(ev(i).phoneme, kNasal);
  return nasal || !lips_shut_[static_cast<std::size_t>(table_.viseme(pj))];
}

// Fig. 10 tongue-only branch + habit 8: look forward into the word (anticipation) when the next
// phoneme has a lip shape; the last phoneme of a word, or one followed by a pause or another
// tongue-only phoneme, looks back; failing that, the nearest lip shape forward in the word.
CoarticulationSolver::Search CoarticulationSolver::lip_target(std::uint32_t i,
                                                              std::uint32_t& target) const {
  const bool next_known = has(i + 1);
  const bool word_last = !next_known || word_break(i, i + 1);
  if (!word_last && lip_target_ok(i, i + 1)) {
    target = i + 1;
    return Search::Found;
  }
  for (std::uint32_t k = 1; k <= kMaxSearch && k <= i; ++k) {
    const std::uint32_t j = i - k;
    if (word_break(j, j + 1)) break;
    if (lip_target_ok(i, j)) {
      target = j;
      return Search::Found;
    }
  }
  if (word_last) return Search::None;
  for (std::uint32_t k = 1; k <= kMaxSearch; ++k) {
    const std::uint32_t j = i + k;
    if (!has(j)) return finished_ ? Search::None : Search::NeedMore;
    if (word_break(j - 1, j)) return Search::None;
    if (lip_target_ok(i, j)) {
      target = j;
      return Search::Found;
    }
  }
  return Search::None;
}

// ---- the pass --------------------------------------------------------------------------------

bool CoarticulationSolver::output_has_room() const noexcept {
  return out_.size() - out_size_ >= 2 * kVisemeCount + 2 && cout_.size() - cout_size_ >= 4;
}

void CoarticulationSolver::advance() noexcept {
  while (resolved_ < count_ && output_has_room()) {
    if (!resolve(resolved_)) break;
    const std::uint32_t i = resolved_++;
    finalize_runs(false, i);
  }
  if (finished_ && resolved_ == count_ && output_has_room()) finalize_runs(true, 0);
}

bool CoarticulationSolver::resolve(std::uint32_t i) noexcept {
  if (!has(i + 1) && !finished_) return false;  // every rule looks at the next phoneme
  const PhonemeEvent& e = ev(i);
  const Phoneme p = e.phoneme;
  const bool has_prev = i > 0;
  const bool has_next = has(i + 1);

  if (pause(i)) {
    // Convention 3 / Fig. 10 "if (Pi isa Pause) Pi = Pi-1": the pause holds the open lip shapes
    // showing at its start (runs that reach the previous phoneme), for at most pause_hold. A
    // pause held whole counts as the previous phoneme, so a duplicate after it merges (habit 1);
    // a longer one ends the run.
    // After a phoneme that closed the jaw (s, a long t, ...) the mouth was not open at the
    // pause's start: nothing is held (holding its lip shape would re-open the jaw in silence).
    if (has_prev && !pause(i - 1) && params_.pause_hold > 0.0 && !jaw_closes(i - 1)) {
      const double dur = e.end - e.start;
      const bool whole = dur <= params_.pause_hold;
      const MediaTime hold_end = e.start + std::min(dur, params_.pause_hold);
      for (std::size_t v = 0; v < runs_.size(); ++v) {
        Run& r = runs_[v];
        if (!r.open || r.a.last_event + 1 != i) continue;
        if (!table_.is_lip_viseme(static_cast<Viseme>(v)) || lips_closing_[v]) continue;
        if (hold_end > r.a.end) r.a.end = hold_end;
        if (whole) r.a.last_event = i;
      }
    }
    return true;
  }

  std::uint32_t target = 0;
  Search search = Search::None;
  const PhonemeShape shape = table_.shape(p);
  const bool needs_lips = shape == PhonemeShape::Neighbours ||
                          (shape == PhonemeShape::Own && !table_.is_lip_viseme(table_.viseme(p)));
  if (needs_lips) {
    search = lip_target(i, target);
    if (search == Search::NeedMore) return false;
  }

  const bool prev_real = has_prev && !pause(i - 1);
  const bool next_real = has_next && !pause(i + 1);

  if (shape == PhonemeShape::Own) {
    const Viseme v = table_.viseme(p);
    // Habit 3: a lip-heavy neighbour replaces the lip shape of a consonant neighbour that is
    // not bilabial or labiodental (vowels keep theirs: Appendix A.1 keeps UX beside w).
    const bool lip_heavy_nb = (prev_real && is(ev(i - 1).phoneme, kLipHeavy)) ||
                              (next_real && is(ev(i + 1).phoneme, kLipHeavy));
    const bool replaced = lip_heavy_nb && !is(p, kVowel) && !is(p, kLipHeavy) &&
                          !is(p, kBilabial | kLabiodental) && table_.is_lip_viseme(v);
    if (!replaced) {
      Articulation a;
      a.viseme = v;
      a.phoneme = p;
      a.power = power(i);
      a.start = e.start;
      a.end = e.end;
      a.first_event = a.last_event = i;
      a.jaw = !is(p, kObstruent | kNasal | kSibilant);
      if (is(p, kLipHeavy)) {
        // Habit 2 (Fig. 10 "start = prev_start, end = next_end"): starts early, ends late.
        if (prev_real) {
          a.start = ev(i - 1).start;
          a.first_event = i - 1;
        }
        if (next_real) {
          a.end = ev(i + 1).end;
          a.last_event = i + 1;
        }
        a.onset = params_.lip_heavy_onset;
        a.offset = params_.lip_heavy_offset;
      } else {
        a.onset = params_.onset_for(p, !has_prev || pause(i - 1),
                                    has_prev && is(ev(i - 1).phoneme, kVowel));
        a.offset = params_.offset;
      }
      insert(a);
    }
  }

  if (search == Search::Found) {
    // Habits 5/8 (Fig. 10 "Pi = Pi+1" / "Pi = Pi-1"): the phoneme shows the lip shape of its
    // target over its own span; duplicates then merge (habit 1), extending the target's arc.
    const Phoneme q = ev(target).phoneme;
    Articulation a;
    a.viseme = table_.viseme(q);
    a.phoneme = q;
    a.power = power(target);
    a.start = e.start;
    a.end = e.end;
    a.first_event = a.last_event = i;
    a.jaw = !is(q, kObstruent | kNasal | kSibilant);
    const bool heavy = is(q, kLipHeavy);
    a.onset = heavy ? params_.lip_heavy_onset : params_.onset;
    a.offset = heavy ? params_.lip_heavy_offset : params_.offset;
    insert(a);
  }

  constraints_for(i);
  return true;
}

void CoarticulationSolver::constraints_for(std::uint32_t i) noexcept {
  const PhonemeEvent& e = ev(i);
  const Phoneme p = e.phoneme;
  const bool has_prev = i > 0;
  const bool has_next = has(i + 1);
  auto mid = [this](std::uint32_t j) { return 0.5 * (ev(j).start.seconds + ev(j).end.seconds); };

  Constraint c;
  c.phoneme = p;
  c.start = e.start;
  c.end = e.end;
  c.event = i;
  c.ramp_in = params_.constraint_ramp;
  c.ramp_out = params_.constraint_ramp;
  if (has_prev) c.ramp_in = std::min(c.ramp_in, e.start.seconds - mid(i - 1));
  if (has_next) c.ramp_out = std::min(c.ramp_out, mid(i + 1) - e.end.seconds);
  c.ramp_in = std::max(c.ramp_in, kMinRamp);
  c.ramp_out = std::max(c.ramp_out, kMinRamp);
  const bool own = table_.shape(p) == PhonemeShape::Own;
  c.viseme = own ? table_.viseme(p) : Viseme::MBP;

  if (jaw_closes(i)) {
    c.kind = Constraint::Kind::JawClosure;
    c.level = own ? table_.parts(c.viseme).jaw : 0.0f;
    c.limit = 1.0f;
    emit(c);
  }
  // Constraints 1/2 (Fig. 10 ensure_lips_close / ensure_lowerlip_close).
  if (own && is(p, kBilabial | kLabiodental)) {
    c.kind = is(p, kBilabial) ? Constraint::Kind::LipClosure : Constraint::Kind::LowerLip;
    c.level = params_.lip_closure_min;
    c.limit = params_.lip_closure_others_max;
    emit(c);
  }
}

// Constraint 3: sibilants narrow the jaw (always). Habits 6/7: obstruents and nasals narrow it
// when longer than one frame or next to another obstruent/nasal; otherwise no effect on jaw.
bool CoarticulationSolver::jaw_closes(std::uint32_t i) const {
  const PhonemeEvent& e = ev(i);
  if (is(e.phoneme, kSibilant)) return true;
  if (!is(e.phoneme, kObstruent | kNasal)) return false;
  const bool cluster = (i > 0 && is(ev(i - 1).phoneme, kObstruent | kNasal)) ||
                       (has(i + 1) && is(ev(i + 1).phoneme, kObstruent | kNasal));
  return cluster || (e.end - e.start) > params_.frame;
}

void CoarticulationSolver::insert(const Articulation& seg) noexcept {
  Run& r = runs_[static_cast<std::size_t>(seg.viseme)];
  if (r.open && seg.first_event <= r.a.last_event + 1) {
    // Habit 1: duplicated visemes are one viseme: one arc over the union, at the larger power.
    Articulation& a = r.a;
    if (seg.start < a.start) {
      a.start = seg.start;
      a.onset = seg.onset;
    }
    if (seg.end > a.end) {
      a.end = seg.end;
      a.offset = seg.offset;
    }
    a.first_event = std::min(a.first_event, seg.first_event);
    a.last_event = std::max(a.last_event, seg.last_event);
    a.power = std::max(a.power, seg.power);
    a.jaw = a.jaw || seg.jaw;
    return;
  }
  if (r.open) emit(r.a);
  r.open = true;
  r.a = seg;
}

void CoarticulationSolver::finalize_runs(bool all, std::uint32_t resolved) noexcept {
  // A run can still grow while a later segment may touch it: segments of events after
  // `resolved` start at event resolved (lip-heavy reach back one), so runs ending before
  // resolved - 1 are final.
  std::array<std::size_t, kVisemeCount> ready{};
  std::size_t n = 0;
  for (std::size_t v = 0; v < runs_.size(); ++v) {
    const Run& r = runs_[v];
    if (r.open && (all || r.a.last_event + 2 <= resolved)) ready[n++] = v;
  }
  std::sort(ready.begin(), ready.begin() + static_cast<std::ptrdiff_t>(n),
            [this](std::size_t x, std::size_t y) {
              const auto& a = runs_[x].a;
              const auto& b = runs_[y].a;
              return a.first_event != b.first_event ? a.first_event < b.first_event : x < y;
            });
  for (std::size_t k = 0; k < n; ++k) {
    emit(runs_[ready[k]].a);
    runs_[ready[k]].open = false;
  }
}

void CoarticulationSolver::emit(const Articulation& a) noexcept {
  if (out_size_ == out_.size()) return;  // cannot happen: advance() checks room first
  out_[(out_head_ + out_size_) % out_.size()] = a;
  ++out_size_;
}

void CoarticulationSolver::emit(const Constraint& c) noexcept {
  if (cout_size_ == cout_.size()) return;
  cout_[(cout_head_ + cout_size_) % cout_.size()] = c;
  ++cout_size_;
}

std::size_t CoarticulationSolver::drain(std::span<Articulation> out) noexcept {
  settled_known_ = false;
  std::size_t n = 0;
  while (n < out.size() && out_size_ > 0) {
    out[n++] = out_[out_head_];
    out_head_ = (out_head_ + 1) % out_.size();
    --out_size_;
  }
  advance();  // resolution may have waited for room
  return n;
}

std::size_t CoarticulationSolver::drain_constraints(std::span<Constraint> out) noexcept {
  settled_known_ = false;
  std::size_t n = 0;
  while (n < out.size() && cout_size_ > 0) {
    out[n++] = cout_[cout_head_];
    cout_head_ = (cout_head_ + 1) % cout_.size();
    --cout_size_;
  }
  advance();
  return n;
}

// Asked for every frame, but it changes only when an event arrives or output is drained: kept
// until then, so a frame does not read every run and queued entry of a cold solver again.
MediaTime CoarticulationSolver::settled_until() const noexcept {
  if (!settled_known_) {
    settled_ = compute_settled_until();
    settled_known_ = true;
  }
  return settled_;
}

MediaTime CoarticulationSolver::compute_settled_until() const noexcept {
  double s = std::numeric_limits<double>::infinity();
  for (const Run& r : runs_)
    if (r.open) s = std::min(s, r.a.start.seconds - r.a.onset);
  for (std::size_t k = 0; k < out_size_; ++k) {
    const Articulation& a = out_[(out_head_ + k) % out_.size()];
    s = std::min(s, a.start.seconds - a.onset);
  }
  for (std::size_t k = 0; k < cout_size_; ++k) {
    const Constraint& c = cout_[(cout_head_ + k) % cout_.size()];
    s = std::min(s, c.start.seconds - c.ramp_in);
  }
  if (!finished_ || resolved_ < count_) {
    if (count_ == 0) return MediaTime{-std::numeric_limits<double>::infinity()};
    // Segments of unresolved events start no earlier than the event before the first of them
    // (a lip-heavy phoneme reaches back one), minus the longest lead.
    const std::uint32_t j = resolved_ == 0 ? 0 : resolved_ - 1;
    s = std::min(s, ev(j).start.seconds - max_lead_);
  }
  return MediaTime{s};
}

}  // namespace jali
