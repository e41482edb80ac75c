#pragma once
// Where one live stream's phoneme events come from (`jali live --phonemes-from`): the live
// recognizer on the captured audio (speech::RecognizerFeed), JSON lines on a file descriptor
// (PhonemeLinesIngest, stdin), OSC messages (OscIngest), or nowhere (the mouth stays neutral).
// This object owns the one that was asked for, in the order its life needs:
//
//   construct   after the engine's last add_stream: the recognizer loads its model (~0.2 s),
//               OSC binds its port, so a missing model or a taken port fails before audio flows
//   start()     after engine.start(): the ingest thread runs
//   capture_callback()  what the capture device calls with each block: the stream's own
//               push, or (recognizer) a fan-out to the stream and to the recognizer's ring,
//               both real-time safe pushes
//   end_of_input()      after the capture stopped: the recognizer's last events go in, OSC stops
//               listening, the stream's input ends, the stdin reader is joined
//
// Threads: all of the above on the control thread; the engine and the stream outlive this.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "runtime/audio/audio_source.h"
#include "runtime/engine/engine.h"
#include "runtime/live/osc_ingest.h"
#include "runtime/live/phoneme_lines_ingest.h"
#include "runtime/live/recognizer_feed.h"

namespace jali::engine {

enum class PhonemeOrigin { Recognizer, Stdin, Osc, None };

// "recognizer", "stdin", "osc", "none"; throws std::invalid_argument for anything else.
PhonemeOrigin parse_phoneme_origin(std::string_view name);

struct LivePhonemesConfig {
  PhonemeOrigin origin = PhonemeOrigin::Recognizer;
  int sample_rate = 0;                             // Recognizer: the captured audio's rate
  std::string listen = "127.0.0.1:39571";          // Osc: HOST:PORT
  int fd = 0;                                      // Stdin: the descriptor read (standard input)
  PhonemeLinesIngest::BadLineHandler on_bad_line;  // Stdin: "stdin:LINE: what was wrong"
};

class LivePhonemes {
 public:
  // Throws RecognizerError (no model) or InputError (an address that cannot be bound).
  LivePhonemes(const LivePhonemesConfig& config, Engine& engine, std::uint32_t stream);
  LivePhonemes(const LivePhonemes&) = delete;
  LivePhonemes& operator=(const LivePhonemes&) = delete;

  // "phonemes recognized from the audio (pocketsphinx)", "phonemes from stdin",
  // "phonemes from OSC ingest on HOST:PORT", "no phoneme input (mouth stays neutral)".
  std::string description() const;
  void start();
  audio::BlockCallback capture_callback();
  // True once stdin ended (never for the other origins): the run is over.
  bool input_ended() const noexcept { return lines_ && lines_->eof(); }
  void end_of_input(std::int64_t now_ns);

  // The origin in use, for its exit statistics; nullptr for the others.
  const speech::RecognizerFeed* recognizer() const noexcept { return feed_.get(); }
  const OscIngest* osc() const noexcept { return osc_.get(); }
  const PhonemeLinesIngest* lines() const noexcept { return lines_.get(); }

 private:
  PhonemeOrigin origin_;
  StreamInput& input_;
  std::unique_ptr<speech::RecognizerFeed> feed_;
  std::unique_ptr<OscIngest> osc_;
  std::unique_ptr<PhonemeLinesIngest> lines_;
};

}  // namespace jali::engine
