#include "runtime/formats/phoneme_timeline.h"

#include <cmath>

#include "coarticulation/vocabulary/phoneme_classes.h"

namespace jali {

double split_fraction(const PhonemeSpelling& s) {
  if (s.count < 2) return 1.0;
  const Phoneme a = s.items[0].phoneme;
  const Phoneme b = s.items[1].phoneme;
  if (is(a, kVowel) && b == Phoneme::r) return 0.6;
  if (is(a, kVowel) && is(b, kVowel)) return 0.5;
  if (a == Phoneme::AX && !is(b, kVowel)) return 0.35;
  return 0.5;
}

void PhonemeTimeline::fill_to(MediaTime t) {
  if (t - end_ > kBoundaryTolerance) add_pause(Phoneme::Silence, end_, t);
}

void PhonemeTimeline::add_pause(Phoneme p, MediaTime start, MediaTime end) {
  fill_to(start);
  if (!events_.empty() && events_.back().phoneme == p && events_.back().word == PhonemeEvent::kNoWord) {
    events_.back().end = end;
    end_ = end;
    return;
  }
  add(p, Stress::None, start, end, PhonemeEvent::kNoWord);
}

void PhonemeTimeline::add_spelling(const PhonemeSpelling& s, MediaTime start, MediaTime end,
                                   std::uint32_t word, bool stress_known) {
  fill_to(start);
  if (s.count == 1) {
    add(s.items[0].phoneme, s.items[0].stress, start, end, word, stress_known);
    return;
  }
  const MediaTime inner{start.seconds + split_fraction(s) * (end - start)};
  add(s.items[0].phoneme, s.items[0].stress, start, inner, word, stress_known);
  add(s.items[1].phoneme, s.items[1].stress, inner, end, word, stress_known);
}

void PhonemeTimeline::add(Phoneme p, Stress stress, MediaTime start, MediaTime end,
                          std::uint32_t word, bool stress_known) {
  // A start within kBoundaryTolerance of the previous end is that boundary (a time written with
  // too few decimals): snapped, so the list is exactly contiguous and no phoneme overlaps the
  // one before it, which the solver would refuse.
  if (std::abs(start.seconds - end_.seconds) <= kBoundaryTolerance && end.seconds > end_.seconds) start = end_;
  PhonemeEvent e;
  e.phoneme = p;
  e.stress = stress;
  e.stress_known = stress_known;
  e.start = start;
  e.end = end;
  e.word = is(p, kPause) ? PhonemeEvent::kNoWord : word;
  if (!is(p, kPause)) has_phoneme_ = true;
  events_.push_back(e);
  end_ = end;
}

std::vector<PhonemeEvent> PhonemeTimeline::finish(const std::vector<WordInterval>& words) && {
  // A pause inside a word does not end it: first/last look at the word's non-pause phonemes.
  std::uint32_t previous = PhonemeEvent::kNoWord;
  for (PhonemeEvent& e : events_) {
    if (e.word == PhonemeEvent::kNoWord) continue;
    e.word_first = e.word != previous;
    previous = e.word;
    if (e.word < words.size()) e.destressed_word = words[e.word].destressed;
  }
  std::uint32_t next = PhonemeEvent::kNoWord;
  for (auto it = events_.rbegin(); it != events_.rend(); ++it) {
    if (it->word == PhonemeEvent::kNoWord) continue;
    it->word_last = it->word != next;
    next = it->word;
  }
  return std::move(events_);
}

}  // namespace jali
