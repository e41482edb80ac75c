#pragma once
// Live phoneme recognition: pocketsphinx in allphone mode with the shipped phone language model
// (en-us-phone.lm.bin), fed incrementally, emitting phoneme events once their segmentation is
// stable. The default phoneme source of `jali live`; `jali stream AUDIO` without --phonemes runs
// the same code over a file through recognize_clip().
//
// Stability rule (docs/recognition.md has the measurements behind the default): after each
// block, the decoder's best partial path is read (its segment list). A segment is final once it
// has stayed exactly the same (phone, first and last frame) in every partial path over the last
// `stability_seconds` of decoded audio; it is then emitted and never revised. The last segment
// of a path is still growing, so a segment is never final before a later one has begun. Later hypotheses that disagree with what was emitted only change
// what comes after the last emitted boundary (a segment that straddles it is clipped to start
// there). At finish() the final path is emitted whole.
//
// Events: contiguous in media time (each starts where the previous ended; the first at 0, the
// last ends at the end of the audio), Silence for pauses and for pocketsphinx's noise fillers.
// The recognizer knows no words and no stress: word = kNoWord, stress None, destressed false,
// stress_known false (the JA/LI estimator then measures every voiced vowel).
// Consecutive Silence events can occur (a pause split by the stability rule); recognize_clip()
// merges them.
//
// Long streams: the search is restarted inside a pause once an utterance is longer than
// max_utterance_seconds (and forced at twice that), which bounds memory and the per-block
// backtrace cost for a stream that runs all evening.
//
// Thread: one non-real-time thread owns a recognizer (the decoder allocates); feed it from the
// audio ring, never from the device callback.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "coarticulation/vocabulary/media_time.h"
#include "coarticulation/vocabulary/phoneme.h"
#include "coarticulation/vocabulary/audio_clip.h"
#include "coarticulation/vocabulary/aligned_speech.h"
#include "runtime/speech/pocketsphinx_decoder.h"

namespace jali::speech {

// The look-ahead `jali stream` and `jali live` default to with recognized phonemes and their
// tentative sets: on held-out speech (Rhubarb mouth classes at phone midpoints) the bilabials
// are best at 90 ms and the classes within a point of their best; at 60 ms both are lower
// (docs/recognition.md, "Tentative phonemes").
inline constexpr double kRecognizedLookAheadMs = 90.0;

struct RecognizerConfig {
  PocketsphinxModel model;
  int sample_rate = 16000;            // Hz of the audio given to process(); resampled to 16 kHz
  double stability_seconds = 0.04;    // how long a segment must stay unchanged before it is final
  double max_utterance_seconds = 20;  // restart the search in a pause after this long
  // After each block's final events, also queue the path's unstable tail as a tentative set
  // (TimedPhonemeEvent::tentative): what is heard but not stable yet, the last one still open
  // (it ends at the audio decoded so far). Lets a streamed face show a phoneme as soon as it is
  // heard instead of ~stability + one phone later.
  bool tentative = false;
};

struct TimedPhonemeEvent {
  PhonemeEvent event;
  // Media time of the input fed when the event became available (the end of the block whose
  // processing emitted it). lag = available - event.end.
  MediaTime available;
  // A tentative event (RecognizerConfig::tentative): replaced by the next set; `first` starts a
  // set. Final events have both false.
  bool tentative = false;
  bool first = false;
};

struct RecognizerCounters {
  std::uint64_t blocks = 0;             // process() calls with samples
  std::uint64_t frames = 0;             // 10 ms feature frames decoded
  std::uint64_t events = 0;             // events emitted
  std::uint64_t utterances = 0;         // searches started (1 + restarts)
  std::uint64_t filler_segments = 0;    // +NSN+/+SPN+ segments, emitted as Silence
  std::uint64_t unknown_segments = 0;   // labels not in our inventory, emitted as Silence
  std::uint64_t clipped_segments = 0;   // segments that began before the last emitted boundary
  std::uint64_t nonfinite_samples = 0;  // NaN/Inf input samples, decoded as 0
};

class PhoneRecognizer {
 public:
  // Loads the model (about 0.2 s). Throws RecognizerError (model missing, pocketsphinx refused)
  // or std::invalid_argument (bad rate / durations).
  explicit PhoneRecognizer(const RecognizerConfig& config);
  ~PhoneRecognizer();
  PhoneRecognizer(const PhoneRecognizer&) = delete;
  PhoneRecognizer& operator=(const PhoneRecognizer&) = delete;

  // The next block of the stream's audio (mono, config.sample_rate, any length). Decodes it and
  // queues the events that became stable. Allocates; may take a few ms per 10 ms of audio.
  void process(std::span<const float> audio);
  // End of the stream: decodes what is left and queues every remaining event. Afterwards
  // process() is ignored.
  void finish();
  // Appends the queued events to `out` in order and returns how many were appended.
  std::size_t pop_events(std::vector<TimedPhonemeEvent>& out);

  // Media time of the audio given so far.
  MediaTime audio_time() const noexcept;
  const RecognizerCounters& counters() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A whole clip through the incremental path, in blocks of `block_samples` of the clip's rate
// (as a device would deliver them; 0 = one block). The events become an AlignedSpeech
// (notation "pocketsphinx", no words, consecutive pauses merged, duration = the clip's).
// If `timed` is given, the events with their availability times are appended to it (with the
// tentative sets when config.tentative is on; the AlignedSpeech holds the final events only).
AlignedSpeech recognize_clip(const AudioClip& clip, RecognizerConfig config,
                             std::size_t block_samples,
                             std::vector<TimedPhonemeEvent>* timed = nullptr);

}  // namespace jali::speech
