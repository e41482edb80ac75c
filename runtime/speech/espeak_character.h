#pragma once
// A TTS character's face for one utterance: the synthesized audio and its phonemes through one
// VoicePipeline, with full anticipation: every phoneme of the utterance is pushed before any of
// its audio (TTS knows them before the sound plays, docs/engine.md). The whole utterance (phonemes
// and audio) exists before it plays, so the pipeline runs with unlimited look-ahead (latency =
// offline: every frame final); `jali say` then emits each frame when the playback clock reaches
// it. A look-ahead of 0 inside the pipeline would only throw information away: measured on the
// corpus sentence, it shortens the onset of the last "p" of "pumpkin pie" from ~110 ms to ~60 ms
// and lowers its apex from 0.7 to 0.5.
//
// Thread: any non-real-time thread (allocates the pipeline).
#include <vector>

#include "coarticulation/vocabulary/frame.h"
#include "runtime/speech/espeak_synth.h"
#include "runtime/pipeline/voice_pipeline.h"

namespace jali {

struct UtteranceFrames {
  std::vector<Frame> frames;   // t = media time within the utterance, index from 0
  PipelineCounters counters;
};

// `config.sample_rate`, `latency` (offline) and `max_pending_phonemes` are set here; the rest
// (fps, JA/LI options) is the caller's. Audio is pushed in blocks of `block` samples.
UtteranceFrames utterance_frames(const SynthesizedSpeech& speech, PipelineConfig config,
                                 std::size_t block = 256);

}  // namespace jali
