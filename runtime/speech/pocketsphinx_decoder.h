#pragma once
// Owner of one pocketsphinx decoder (Debian pocketsphinx 0.8+5prealpha, C API), configured for
// any search this project uses:
//  - allphone: phone recognition with the shipped phone language model (live recognizer);
//  - grammar: a finite-state grammar that the caller builds (transcript alignment);
//  - words: word recognition with the shipped word language model and dictionary, which the
//    caller loads into the decoder (word_recognizer.h).
// Construction checks the model files first so a missing or broken model gives one clear line
// (RecognizerError) instead of pocketsphinx's log or its exit().
//
// Logging: pocketsphinx and sphinxbase write a lot to stderr. Unless the environment variable
// JALI_SPEECH_LIBRARY_LOGS=1 is set, sphinxbase's (process-wide) log is switched off before the
// configuration is parsed: the effect of `-logfn /dev/null` without its reopening of the log
// stream, which is not safe while another decoder runs (see the .cpp).
//
// Thread: a decoder is used by one thread at a time; it allocates (never on a real-time thread).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "coarticulation/vocabulary/audio_clip.h"

struct ps_decoder_s;
struct cmd_ln_s;

namespace jali::speech {

class RecognizerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the model lives. Defaults: Debian's pocketsphinx-en-us package.
struct PocketsphinxModel {
  std::string acoustic_model = "/usr/share/pocketsphinx/model/en-us/en-us";        // -hmm dir
  std::string phone_lm = "/usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin";  // allphone
  std::string word_lm = "/usr/share/pocketsphinx/model/en-us/en-us.lm.bin";         // words
  std::string dictionary = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";  // words
};

// The four files as Debian's pocketsphinx-en-us lays them out under `dir` (default
// /usr/share/pocketsphinx/model/en-us): en-us/ (acoustic model), en-us-phone.lm.bin,
// en-us.lm.bin, cmudict-en-us.dict.
PocketsphinxModel pocketsphinx_model_in(const std::string& dir);

// Allphone: the decoder runs the phone loop. Grammar and Words: the decoder starts with an
// empty dictionary and no search; the caller adds words and sets one. Words also checks that
// word_lm and dictionary exist.
enum class DecoderSearch { Allphone, Grammar, Words };

class PocketsphinxDecoder {
 public:
  // extra: further "-name", "value" options (e.g. {"-beam", "1e-100"}); they win over ours.
  // Throws RecognizerError naming the missing file or the option pocketsphinx refused.
  PocketsphinxDecoder(const PocketsphinxModel& model, DecoderSearch search,
                      const std::vector<std::pair<std::string, std::string>>& extra = {});
  ~PocketsphinxDecoder();
  PocketsphinxDecoder(const PocketsphinxDecoder&) = delete;
  PocketsphinxDecoder& operator=(const PocketsphinxDecoder&) = delete;

  ps_decoder_s* get() const noexcept { return ps_; }

  // The sample rate the model's front end runs at (Hz; 16000 for en-us).
  static constexpr int kSampleRate = 16000;
  // Feature frames per second (-frate default; every segment time is a multiple of 1/100 s).
  static constexpr int kFrameRate = 100;

 private:
  cmd_ln_s* config_ = nullptr;
  ps_decoder_s* ps_ = nullptr;
};

// True when JALI_SPEECH_LIBRARY_LOGS=1: pocketsphinx's own log goes to stderr.
bool speech_library_logs_enabled();

// Frame → media time of a frame boundary (seconds from the decoder's first sample).
// Frame f's analysis window covers samples [160 f, 160 f + 410) at 16 kHz (10 ms shift,
// 0.025625 s window: sphinxbase's -frate 100 and -wlen defaults), so its centre is at
// 10 f + 12.8 ms; the boundary between frames f-1 and f is placed halfway between their centres,
// 10 f + 7.8 ms, not at 10 f (the start of frame f's window, which makes every boundary ~8 ms
// early: docs/recognition.md has the measurement).
double frame_boundary_seconds(int frame);

// The clip as the decoder's input: resampled to kSampleRate, 16-bit (clipped at full scale).
std::vector<std::int16_t> decoder_pcm(const AudioClip& clip);

}  // namespace jali::speech
