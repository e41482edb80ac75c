#pragma once
// Feeds a complete phoneme list (a file's alignment, a synthesized utterance's events) into a
// VoicePipeline a few seconds ahead of its audio instead of all at once. With every frame held
// until final (latency = nullopt) the frames are the same either way, but the frame sampler
// then holds the motion-curve pulses of those seconds rather than of the whole file: its
// capacity is fixed, and a 5-minute file pushed at once overflowed it (PipelineCounters::
// pulses_dropped), which garbled the later minutes.
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "coarticulation/vocabulary/phoneme.h"
#include "runtime/pipeline/voice_pipeline.h"

namespace jali {

class PhonemesAhead {
 public:
  // Beyond the model's horizon (about 1.2 s, the longest reach of an articulation's context),
  // so no frame waits on a phoneme that is not in yet.
  static constexpr double kLeadSeconds = 3.0;

  PhonemesAhead(VoicePipeline& pipeline, std::span<const PhonemeEvent> phonemes)
      : pipeline_(pipeline), phonemes_(phonemes) {}

  // Before pushing audio that ends at `seconds`: every phoneme starting before seconds + lead.
  void audio_until(double seconds) noexcept { push_before(seconds + kLeadSeconds); }
  // Before finish(): the rest.
  void all() noexcept { push_before(std::numeric_limits<double>::infinity()); }

 private:
  void push_before(double t) noexcept {
    while (next_ < phonemes_.size() && phonemes_[next_].start.seconds < t) pipeline_.push_phoneme(phonemes_[next_++]);
  }

  VoicePipeline& pipeline_;
  std::span<const PhonemeEvent> phonemes_;
  std::size_t next_ = 0;
};

// Streams a complete utterance through `pipeline` (at `sample_rate`): its audio in blocks of
// `block` samples, its phonemes PhonemesAhead, then finish(); appends every frame to `frames`.
// What an offline render and a synthesized utterance both do.
void stream_complete(VoicePipeline& pipeline, std::span<const float> audio, int sample_rate,
                     std::span<const PhonemeEvent> phonemes, std::size_t block, std::vector<Frame>& frames);

}  // namespace jali
