#pragma once
// Builds the contiguous phoneme list every phoneme-file reader delivers (aligned_speech.h):
// fills gaps with Silence, snaps a start within kBoundaryTolerance of the previous end onto it
// (exactly contiguous, no overlap), merges consecutive pauses, splits two-phoneme spellings, and sets
// the word flags at the end. Load time only. The readers check order and overlaps first
// (they know the file's line numbers); this class assumes events arrive in time order.
#include <vector>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/aligned_speech.h"

namespace jali {

// Two times closer than this are the same boundary (0.1 ms: under 5 samples at 48 kHz, far
// below an aligner's 10 ms frame, above the rounding of times written with 4 decimals).
inline constexpr double kBoundaryTolerance = 1e-4;

// Share of the interval the first of two phonemes spelled by one label gets. The rule is the
// dev corpus's own (tests/data/corpus/README.md, "Phone mapping"): vowel + r (espeak A@ -> AA r)
// 60 %, vowel + vowel (aI@ -> AY AX) 50 %, schwa + syllabic consonant (@L, IPA n̩ -> AX n) 35 %;
// anything else halves.
double split_fraction(const PhonemeSpelling& s);

class PhonemeTimeline {
 public:
  explicit PhonemeTimeline(MediaTime start) : end_(start) {}

  // Appends a pause (Silence or Breath) [start, end); merges into a previous pause of the same kind.
  void add_pause(Phoneme p, MediaTime start, MediaTime end);
  // Appends the phonemes a label spells, sharing [start, end) by split_fraction().
  // stress_known false: the source knew no lexical stress (PhonemeEvent::stress_known).
  void add_spelling(const PhonemeSpelling& s, MediaTime start, MediaTime end, std::uint32_t word,
                    bool stress_known = true);
  // Silence from the current end to `t` if they are more than kBoundaryTolerance apart.
  void fill_to(MediaTime t);

  MediaTime end() const { return end_; }
  bool has_phoneme() const { return has_phoneme_; }
  std::size_t size() const { return events_.size(); }

  // Sets word_first / word_last / destressed_word from `words` and hands the list over.
  std::vector<PhonemeEvent> finish(const std::vector<WordInterval>& words) &&;

 private:
  void add(Phoneme p, Stress stress, MediaTime start, MediaTime end, std::uint32_t word,
           bool stress_known = true);

  std::vector<PhonemeEvent> events_;
  MediaTime end_;
  bool has_phoneme_ = false;
};

}  // namespace jali
