#include "runtime/speech/espeak_character.h"

#include <algorithm>
#include <array>

#include "runtime/phonemes_ahead.h"

namespace jali {

UtteranceFrames utterance_frames(const SynthesizedSpeech& speech, PipelineConfig config, std::size_t block) {
  UtteranceFrames out;
  if (speech.samples.empty()) return out;
  config.sample_rate = speech.sample_rate;
  config.latency = std::nullopt;  // the utterance is complete before it plays: frames are final
  config.max_pending_phonemes = std::max(config.max_pending_phonemes, speech.speech.phonemes.size() + 1);
  VoicePipeline pipeline(config);
  PhonemesAhead phonemes(pipeline, speech.speech.phonemes);
  std::array<Frame, 64> buf;
  auto drain = [&] {
    for (std::size_t n; (n = pipeline.pull_frames(buf)) > 0;) out.frames.insert(out.frames.end(), buf.begin(), buf.begin() + n);
  };
  block = std::max<std::size_t>(block, 1);
  const std::span<const float> audio(speech.samples);
  for (std::size_t i = 0; i < audio.size(); i += block) {
    const std::size_t n = std::min(block, audio.size() - i);
    phonemes.audio_until(static_cast<double>(i + n) / speech.sample_rate);
    pipeline.push_audio(audio.subspan(i, n));
    drain();
  }
  phonemes.all();
  pipeline.finish();
  drain();
  out.counters = pipeline.counters();
  return out;
}

}  // namespace jali
