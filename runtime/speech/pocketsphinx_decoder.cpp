#include "runtime/speech/pocketsphinx_decoder.h"

#include <pocketsphinx.h>
#include <sphinxbase/err.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "analysis/resampler.h"

namespace jali::speech {

namespace {

// Frame shift and analysis window (sphinxbase defaults -frate 100, -wlen 0.025625 s; the en-us
// feat.params keeps both).
constexpr double kFrameShiftSeconds = 0.01;
constexpr double kWindowSeconds = 0.025625;

std::mutex& config_mutex() {
  static std::mutex m;
  return m;
}

void require_file(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw RecognizerError("speech model: " + what + " not found: " + path.string() +
                          " (Debian package pocketsphinx-en-us; or set the model path)");
}

}  // namespace

bool speech_library_logs_enabled() {
  const char* v = std::getenv("JALI_SPEECH_LIBRARY_LOGS");
  return v != nullptr && std::strcmp(v, "1") == 0;
}

double frame_boundary_seconds(int frame) {
  if (frame <= 0) return 0.0;
  return frame * kFrameShiftSeconds + (kWindowSeconds - kFrameShiftSeconds) / 2.0;
}

PocketsphinxModel pocketsphinx_model_in(const std::string& dir) {
  const std::string d = !dir.empty() && dir.back() == '/' ? dir.substr(0, dir.size() - 1) : dir;
  PocketsphinxModel m;
  m.acoustic_model = d + "/en-us";
  m.phone_lm = d + "/en-us-phone.lm.bin";
  m.word_lm = d + "/en-us.lm.bin";
  m.dictionary = d + "/cmudict-en-us.dict";
  return m;
}

std::vector<std::int16_t> decoder_pcm(const AudioClip& clip) {
  StreamingResampler resampler(clip.sample_rate, PocketsphinxDecoder::kSampleRate);
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(clip.duration_seconds() * PocketsphinxDecoder::kSampleRate) + 16);
  resampler.process(clip.samples, out);
  resampler.finish(out);
  std::vector<std::int16_t> pcm(out.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    pcm[i] = static_cast<std::int16_t>(std::lround(std::clamp(out[i], -1.0f, 1.0f) * 32767.0f));
  return pcm;
}

PocketsphinxDecoder::PocketsphinxDecoder(const PocketsphinxModel& model, DecoderSearch search,
                                         const std::vector<std::pair<std::string, std::string>>& extra) {
  namespace fs = std::filesystem;
  const fs::path hmm(model.acoustic_model);
  std::error_code ec;
  if (!fs::is_directory(hmm, ec))
    throw RecognizerError("speech model: acoustic model directory not found: " + hmm.string() +
                          " (Debian package pocketsphinx-en-us; or set the model path)");
  // The files pocketsphinx's acoustic model loader opens (acmod_init, bin_mdef, ms_mgau/ptm).
  for (const char* f : {"mdef", "means", "variances", "transition_matrices", "feat.params", "noisedict"})
    require_file(hmm / f, std::string("acoustic model file '") + f + "'");
  if (search == DecoderSearch::Allphone) require_file(model.phone_lm, "phone language model");
  if (search == DecoderSearch::Words) {
    require_file(model.word_lm, "word language model");
    require_file(model.dictionary, "pronunciation dictionary");
  }

  const bool logs = speech_library_logs_enabled();
  std::vector<std::string> args = {"jali",
                                   "-hmm", model.acoustic_model,
                                   // -remove_silence off: the VAD drops frames and shifts every
                                   // later time (corpus README, pocketsphinx section).
                                   "-remove_silence", "no",
                                   // dither on, fixed seed: digital silence (synthetic speech,
                                   // muted inputs) otherwise gives log(0) features; seeded so a
                                   // run is reproducible.
                                   "-dither", "yes", "-seed", "1"};
  if (search == DecoderSearch::Allphone) {
    args.insert(args.end(), {"-allphone", model.phone_lm, "-backtrace", "no"});
  }
  for (const auto& [name, value] : extra) {
    args.push_back(name);
    args.push_back(value);
  }
  std::vector<char*> argv;
  argv.reserve(args.size());
  for (auto& a : args) argv.push_back(a.data());

  // sphinxbase's log target and its configuration parser are process-wide state. Silencing is
  // done with err_set_logfp(NULL) (logging off) and not with `-logfn /dev/null`: ps_init opens
  // -logfn with err_set_logfile, which fcloses the previous log stream, a use-after-free for a
  // decoder logging on another thread at that moment (two streams, or alignment during `live`).
  std::lock_guard lock(config_mutex());
  if (!logs) err_set_logfp(nullptr);
  config_ = cmd_ln_parse_r(nullptr, ps_args(), static_cast<int32>(argv.size()), argv.data(), TRUE);
  if (config_ == nullptr)
    throw RecognizerError("speech recognizer: pocketsphinx refused its configuration (options: " +
                          [&] {
                            std::string s;
                            for (std::size_t i = 1; i < args.size(); ++i) s += (i > 1 ? " " : "") + args[i];
                            return s;
                          }() +
                          ")");
  ps_ = ps_init(config_);
  if (ps_ == nullptr) {
    cmd_ln_free_r(config_);
    config_ = nullptr;
    throw RecognizerError("speech recognizer: pocketsphinx could not load the model in " +
                          model.acoustic_model +
                          " (run with JALI_SPEECH_LIBRARY_LOGS=1 to see pocketsphinx's log)");
  }
}

PocketsphinxDecoder::~PocketsphinxDecoder() {
  if (ps_ != nullptr) ps_free(ps_);
  if (config_ != nullptr) cmd_ln_free_r(config_);
}

}  // namespace jali::speech
