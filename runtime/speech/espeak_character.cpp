#include "runtime/speech/espeak_character.h"

#include <algorithm>

#include "runtime/pipeline/phonemes_ahead.h"

namespace jali {

UtteranceFrames utterance_frames(const SynthesizedSpeech& speech, PipelineConfig config, std::size_t block) {
  UtteranceFrames out;
  if (speech.samples.empty()) return out;
  config.sample_rate = speech.sample_rate;
  config.latency = std::nullopt;  // the utterance is complete before it plays: frames are final
  config.max_pending_phonemes = std::max(config.max_pending_phonemes, speech.speech.phonemes.size() + 1);
  VoicePipeline pipeline(config);
  stream_complete(pipeline, speech.samples, speech.sample_rate, speech.speech.phonemes, block, out.frames);
  out.counters = pipeline.counters();
  return out;
}

}  // namespace jali
