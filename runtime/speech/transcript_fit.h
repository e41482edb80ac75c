#pragma once
// Does a transcript fit its audio? After alignment (phone_alignment.h) two signs say it does
// not:
//  - the text is far too long or too short for the sound there is: phonemes per second of
//    sounding audio (speech_fit.h) outside what speech has;
//  - the aligned path scores far below the best free phone sequence on the same audio (the
//    allphone decode, recognize_phones_offline): the mean acoustic score per frame of the
//    alignment minus that of the phone loop. Both are scored against the same acoustic model,
//    so a voice the model fits poorly (espeak-ng) lowers both and not their difference.
// Each failed check is one warning line. Thresholds from docs/recognition.md ("Transcript fit"):
// on the 71 held-out utterances no true transcript fails either, half of the transcripts of
// another utterance fail the score check.
#include <string>
#include <vector>

#include "runtime/pipeline/speech_fit.h"
#include "runtime/speech/phone_alignment.h"

namespace jali::speech {

struct TranscriptFitConfig {
  double min_phonemes_per_second = 4.0;  // per second of sounding audio
  double max_phonemes_per_second = 25.0;
  double max_score_deficit = 4.0;  // alignment below the phone loop, per frame (natural log)
};

// phone_loop_score_per_frame: recognize_phones_offline's score of the same clip.
std::vector<std::string> transcript_fit_warnings(const AlignmentQuality& quality,
                                                 double phone_loop_score_per_frame, const SpeechFit& fit,
                                                 const TranscriptFitConfig& config = {});

}  // namespace jali::speech
