#pragma once
// The one espeak-ng instance of the process. espeak-ng keeps all of its state in globals
// (voice, parameters, callbacks, the translator), so every use of the library in jali goes
// through an EspeakSession, which holds a process-wide mutex for its lifetime: G2P and
// synthesis from several threads are serialized, never interleaved. Do not call espeak-ng
// directly anywhere else.
//
// Thread: any non-real-time thread. Constructing a session blocks until no other session
// exists. The first session initializes espeak-ng (AUDIO_OUTPUT_SYNCHRONOUS, phoneme events
// on) once for the life of the process; that can throw EspeakError (no data files, bad voice).
// espeak-ng is never terminated: in 1.51 a second espeak_Terminate of a process always hangs
// (docs/tts.md, "espeak-ng 1.51 in one long-lived process").
#include <mutex>
#include <stdexcept>
#include <string>

namespace jali {

// espeak-ng failed to initialize, or rejected a voice or a parameter.
class EspeakError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EspeakSession {
 public:
  EspeakSession();  // locks; initializes espeak-ng on first use
  ~EspeakSession();
  EspeakSession(const EspeakSession&) = delete;
  EspeakSession& operator=(const EspeakSession&) = delete;

  // Selects a voice by espeak-ng name ("en-us", "en", "en-gb-x-rp"). Throws EspeakError for an
  // unknown voice, naming it.
  //
  // Every espeak_SetVoiceByName puts a voice-change command into espeak-ng's 170-entry wave
  // generator queue, and only a synthesis takes commands out of it; espeak_TextToPhonemes never
  // does. Left to pile up (one per G2P call), they make a later synthesis drop its first
  // phoneme and word events (from ~24 queued) and wrap the queue at 170. So the voice is
  // selected only when it is not already the selected one, and after kMaxQueuedVoiceChanges
  // changes without a synthesis the queue is emptied by synthesizing empty text (silence only:
  // the next synthesis is sample for sample what it would have been).
  void set_voice(const std::string& voice);

  // The synthesizer calls this after each espeak_Synth: the queue is empty again, and the
  // selected voice is no longer known (text can switch voices), so the next set_voice selects.
  void synthesis_done() noexcept;

  // The output sample rate of espeak-ng's synthesizer (22050 Hz for its voices).
  int sample_rate() const noexcept;

  static constexpr int kMaxQueuedVoiceChanges = 8;

 private:
  void drain_command_queue();
  std::unique_lock<std::mutex> lock_;
};

}  // namespace jali
