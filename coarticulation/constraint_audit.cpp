#include "coarticulation/constraint_audit.h"

#include <algorithm>

#include "coarticulation/vocabulary/phoneme_classes.h"

namespace jali {

namespace {
constexpr float kLipFloor = 0.5f;      // the audit's bar for MBP / FV
constexpr float kTolerance = 1e-6f;
constexpr std::size_t kVowelReach = 4;  // phonemes

double mid(const PhonemeEvent& e) { return 0.5 * (e.start.seconds + e.end.seconds); }
bool is_pause(const PhonemeEvent& e, const VisemeTable& t) {
  return is(e.phoneme, kPause) || t.shape(e.phoneme) == PhonemeShape::None;
}
}  // namespace

AuditReport audit_constraints(std::span<const PhonemeEvent> events, const VisemeTable& table,
                              const std::function<void(MediaTime, Frame&)>& sample,
                              std::size_t max_failures) {
  // Which phonemes are checked, and against which vowels.
  struct Check {
    std::size_t event;
    AuditFailure::Which which;
    long before = -1, after = -1;  // neighbouring vowels (sibilants)
  };
  std::vector<Check> checks;
  std::vector<double> times;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Phoneme p = events[i].phoneme;
    if (table.shape(p) != PhonemeShape::Own) continue;
    if (is(p, kBilabial)) checks.push_back({i, AuditFailure::Which::Bilabial});
    else if (is(p, kLabiodental)) checks.push_back({i, AuditFailure::Which::Labiodental});
    else if (is(p, kSibilant)) {
      Check c{i, AuditFailure::Which::Sibilant};
      for (std::size_t k = 1; k <= kVowelReach && k <= i; ++k) {
        if (is_pause(events[i - k], table)) break;
        if (is(events[i - k].phoneme, kVowel)) { c.before = static_cast<long>(i - k); break; }
      }
      for (std::size_t k = 1; k <= kVowelReach && i + k < events.size(); ++k) {
        if (is_pause(events[i + k], table)) break;
        if (is(events[i + k].phoneme, kVowel)) { c.after = static_cast<long>(i + k); break; }
      }
      if (c.before < 0 && c.after < 0) continue;
      if (c.before >= 0) times.push_back(mid(events[static_cast<std::size_t>(c.before)]));
      if (c.after >= 0) times.push_back(mid(events[static_cast<std::size_t>(c.after)]));
      checks.push_back(c);
    } else {
      continue;
    }
    times.push_back(mid(events[i]));
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::vector<Frame> frames(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) sample(MediaTime{times[k]}, frames[k]);
  auto frame_at = [&](double t) -> const Frame& {
    return frames[static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), t) - times.begin())];
  };

  AuditReport r;
  auto fail = [&](const Check& c, double t, float value, float bound) {
    if (r.failures.size() < max_failures) r.failures.push_back({c.which, c.event, MediaTime{t}, value, bound});
  };
  for (const Check& c : checks) {
    const PhonemeEvent& e = events[c.event];
    const double t = mid(e);
    const Frame& f = frame_at(t);
    if (c.which == AuditFailure::Which::Sibilant) {
      float vowel_jaw = 0.0f;
      if (c.before >= 0) vowel_jaw = std::max(vowel_jaw, frame_at(mid(events[static_cast<std::size_t>(c.before)])).jaw);
      if (c.after >= 0) vowel_jaw = std::max(vowel_jaw, frame_at(mid(events[static_cast<std::size_t>(c.after)])).jaw);
      ++r.sibilant.checked;
      if (f.jaw <= 0.5f * vowel_jaw + kTolerance) ++r.sibilant.satisfied;
      else fail(c, t, f.jaw, 0.5f * vowel_jaw);
      continue;
    }
    ConstraintShare& share =
        c.which == AuditFailure::Which::Bilabial ? r.bilabial : r.labiodental;
    const Viseme own = table.viseme(e.phoneme);
    const float w = f.visemes[static_cast<std::size_t>(own)];
    float other = 0.0f;
    for (int v = 0; v < kVisemeCount; ++v) {
      const auto vis = static_cast<Viseme>(v);
      if (vis == own || !table.is_lip_viseme(vis) || table.is_lip_heavy_viseme(vis)) continue;
      other = std::max(other, f.visemes[static_cast<std::size_t>(v)]);
    }
    ++share.checked;
    if (w + kTolerance < kLipFloor) fail(c, t, w, kLipFloor);
    else if (other > w + kTolerance) fail(c, t, other, w);
    else ++share.satisfied;
  }
  return r;
}

}  // namespace jali
