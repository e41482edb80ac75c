#include "runtime/pipeline/phonemes_ahead.h"

#include <algorithm>
#include <array>

namespace jali {

void stream_complete(VoicePipeline& pipeline, std::span<const float> audio, int sample_rate,
                     std::span<const PhonemeEvent> phonemes, std::size_t block, std::vector<Frame>& frames) {
  PhonemesAhead ahead(pipeline, phonemes);
  std::array<Frame, 64> scratch;
  auto drain = [&] {
    for (std::size_t n; (n = pipeline.pull_frames(scratch)) > 0;)
      frames.insert(frames.end(), scratch.begin(), scratch.begin() + static_cast<long>(n));
  };
  block = std::max<std::size_t>(block, 1);
  for (std::size_t i = 0; i < audio.size(); i += block) {
    const std::size_t n = std::min(block, audio.size() - i);
    ahead.audio_until(static_cast<double>(i + n) / sample_rate);
    pipeline.push_audio(audio.subspan(i, n));
    drain();
  }
  ahead.all();
  pipeline.finish();
  drain();
}

}  // namespace jali
