#include "runtime/live/live_phonemes.h"

#include <stdexcept>

namespace jali::engine {

PhonemeOrigin parse_phoneme_origin(std::string_view name) {
  if (name == "recognizer") return PhonemeOrigin::Recognizer;
  if (name == "stdin") return PhonemeOrigin::Stdin;
  if (name == "osc") return PhonemeOrigin::Osc;
  if (name == "none") return PhonemeOrigin::None;
  throw std::invalid_argument("unknown phoneme origin '" + std::string(name) +
                              "' (expected recognizer, stdin, osc or none)");
}

LivePhonemes::LivePhonemes(const LivePhonemesConfig& config, Engine& engine, std::uint32_t stream)
    : origin_(config.origin), input_(engine.input(stream)) {
  switch (origin_) {
    case PhonemeOrigin::Recognizer: {
      speech::RecognizerFeedConfig fc;
      fc.recognizer.sample_rate = config.sample_rate;
      fc.recognizer.tentative = true;  // heard phonemes reach provisional frames at once
      feed_ = std::make_unique<speech::RecognizerFeed>(fc, input_);
      break;
    }
    case PhonemeOrigin::Osc: {
      OscIngestConfig ic;
      ic.listen = config.listen;
      osc_ = std::make_unique<OscIngest>(ic, engine);
      break;
    }
    case PhonemeOrigin::Stdin:
      lines_ = std::make_unique<PhonemeLinesIngest>(config.fd, input_, "stdin", config.on_bad_line);
      break;
    case PhonemeOrigin::None:
      break;
  }
}

std::string LivePhonemes::description() const {
  switch (origin_) {
    case PhonemeOrigin::Recognizer:
      return "phonemes recognized from the audio (pocketsphinx)";
    case PhonemeOrigin::Stdin:
      return "phonemes from stdin";
    case PhonemeOrigin::Osc:
      return "phonemes from " + osc_->description();
    case PhonemeOrigin::None:
      break;
  }
  return "no phoneme input (mouth stays neutral)";
}

void LivePhonemes::start() {
  if (lines_) lines_->start();
  if (osc_) osc_->start();
  if (feed_) feed_->start();
}

audio::BlockCallback LivePhonemes::capture_callback() {
  if (!feed_) return input_.block_callback();
  // Two pointers: std::function stores the lambda without allocating.
  StreamInput* input = &input_;
  speech::RecognizerFeed* recognizer = feed_.get();
  return [input, recognizer](std::span<const float> mono, std::uint64_t first, std::int64_t arrival) {
    input->push_audio(mono, first, arrival);
    recognizer->push_audio(mono, first);
  };
}

void LivePhonemes::end_of_input(std::int64_t now_ns) {
  // The recognizer's last events go in before the stream ends (they would be lost after).
  if (feed_) feed_->finish();
  if (osc_) osc_->stop();
  input_.end_of_input(now_ns);
  if (lines_) lines_->stop();
}

}  // namespace jali::engine
