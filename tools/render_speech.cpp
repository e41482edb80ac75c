#include "tools/render_speech.h"

#include <cstdio>
#include <optional>

#include "runtime/formats/phoneme_file.h"
#include "runtime/formats/text_decoding.h"
#include "runtime/pipeline/speech_fit.h"
#include "runtime/speech/phone_alignment.h"
#include "runtime/speech/speech_from_audio.h"
#include "runtime/speech/transcript_fit.h"

namespace jali::cli {

namespace {

void warn(const std::string& line) { std::fprintf(stderr, "jali render: warning: %s\n", line.c_str()); }

}  // namespace

AlignedSpeech render_speech(const AudioClip& clip, const RenderSpeechSource& source, ProgressLine& progress) {
  const speech::PocketsphinxModel model = source.speech_model.empty()
                                              ? speech::PocketsphinxModel{}
                                              : speech::pocketsphinx_model_in(source.speech_model);
  AlignedSpeech speech;
  std::optional<speech::AlignmentQuality> quality;
  if (!source.phoneme_path.empty()) {
    speech = read_phoneme_file(source.phoneme_path);
  } else if (!source.transcript_path.empty() || !source.text.empty()) {
    const std::string text =
        source.transcript_path.empty()
            ? source.text
            : decode_text(read_file_bytes(source.transcript_path), source.transcript_path).utf8;
    quality.emplace();
    speech::AlignmentConfig alignment;
    alignment.model = model;
    speech = speech::align_text(clip, text, alignment, {}, progress.callback(), &*quality);
  } else {
    speech::AudioOnlyConfig config = speech::parse_audio_only_settings(source.recognizer);
    config.words.model = config.alignment.model = model;
    speech = speech::speech_from_audio(clip, config, progress.callback()).speech;
  }
  const SpeechFit fit = measure_speech_fit(clip, speech);
  double free_score = 0.0;
  if (quality) {
    progress.update("checking the transcript against the audio", -1.0);
    // The free phone loop at -lw 2.0 (the lowest phone error rate): the thresholds of
    // transcript_fit.h were measured with it.
    speech::recognize_phones_offline(clip, model, 2.0, &free_score);
  }
  progress.clear();
  if (quality)
    for (const std::string& line : speech::transcript_fit_warnings(*quality, free_score, fit)) warn(line);
  for (const std::string& line : speech_fit_warnings(fit)) warn(line);
  return speech;
}

}  // namespace jali::cli
