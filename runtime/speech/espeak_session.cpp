#include "runtime/speech/espeak_session.h"

#include <espeak-ng/espeak_ng.h>
#include <espeak-ng/speak_lib.h>

namespace jali {

namespace {
std::mutex& espeak_mutex() {
  static std::mutex m;
  return m;
}
// Guarded by espeak_mutex(). 0 = not yet initialized.
int g_sample_rate = 0;
std::string g_voice;              // the voice selected and not since disturbed; empty = unknown
int g_queued_voice_changes = 0;   // espeak_SetVoiceByName calls since the last synthesis

int ignore_audio(short*, int, espeak_EVENT*) { return 0; }
}  // namespace

EspeakSession::EspeakSession() : lock_(espeak_mutex()) {
  if (g_sample_rate > 0) return;
  // espeakINITIALIZE_DONT_EXIT: without it espeak-ng calls exit() when its data is missing.
  const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                     espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0)
    throw EspeakError("espeak-ng: initialization failed (is the espeak-ng-data package installed?)");
  g_sample_rate = rate;
}

EspeakSession::~EspeakSession() = default;

void EspeakSession::set_voice(const std::string& voice) {
  if (!g_voice.empty() && voice == g_voice) return;
  if (g_queued_voice_changes >= kMaxQueuedVoiceChanges) drain_command_queue();
  g_voice.clear();  // a refused name may leave espeak-ng's voice half changed
  ++g_queued_voice_changes;
  if (espeak_SetVoiceByName(voice.c_str()) != EE_OK)
    throw EspeakError("espeak-ng: unknown voice '" + voice + "' (list them with: espeak-ng --voices)");
  g_voice = voice;
}

void EspeakSession::synthesis_done() noexcept {
  g_queued_voice_changes = 0;
  g_voice.clear();
}

void EspeakSession::drain_command_queue() {
  // Empty text: espeak-ng applies the queued voice changes and plays a pause. Silence moves none
  // of the wave generator's running state (pitch flutter phase, gain, cycle count), so later
  // audio is unchanged (measured: identical samples with 0, 1 or 5 drains before; docs/tts.md).
  espeak_SetSynthCallback(ignore_audio);
  espeak_Synth("", 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, nullptr);
  espeak_SetSynthCallback(nullptr);
  g_queued_voice_changes = 0;
  // The voice it leaves selected is the last one set; g_voice is unchanged.
}

int EspeakSession::sample_rate() const noexcept { return g_sample_rate; }

}  // namespace jali
