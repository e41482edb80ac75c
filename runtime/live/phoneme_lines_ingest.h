#pragma once
// JSON lines of phoneme events (docs/phoneme-events.md) read from a file descriptor (`jali live
// --phonemes-from stdin`) into one engine stream, each event released on arrival.
//
//   producer --pipe/stdin--> reader thread: decode_live_phoneme_line --> input.push_phoneme
//
// A bad line is reported once (through the handler, on the reader thread) and counted; it never
// stops the stream. A full phoneme queue drops the event and counts it in the engine's
// statistics. The reader polls with a short timeout, so stop() ends it promptly and the thread
// is always joined, never detached. Nothing here touches a real-time thread.
//
// Threads: construct, start(), stop() on the control thread; eof() and bad_lines() from any
// thread. The stream input must outlive this object (or its stop()).
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <thread>

#include "coarticulation/vocabulary/phoneme.h"
#include "runtime/engine/stream_input.h"

namespace jali::engine {

// The events one line stands for: none for a blank or '#' line, two for a label that spells
// two phonemes. A line carries everything a live stream needs, so lines decode independently:
// a phoneme's word is the line's word_index (kNoWord without one; pauses never have one), and
// word_first / word_last are as the line states them (a live producer knows them; nothing can
// wait for the next line to find out).
struct LinePhonemes {
  std::array<PhonemeEvent, 2> events{};
  int count = 0;
};

// Returns "" on success, else what was expected and what was found (the message of
// parse_phoneme_event_line, docs/phoneme-events.md). Allocates: the ingest thread only.
std::string decode_live_phoneme_line(std::string_view line, LinePhonemes& out);

class PhonemeLinesIngest {
 public:
  // Called with "ORIGIN:LINE: what was wrong" for each bad line (on the reader thread).
  using BadLineHandler = std::function<void(const std::string& message)>;

  // `origin` names the input in messages ("stdin"). The descriptor is read, never closed.
  PhonemeLinesIngest(int fd, StreamInput& input, std::string origin, BadLineHandler on_bad_line);
  ~PhonemeLinesIngest();  // stop()
  PhonemeLinesIngest(const PhonemeLinesIngest&) = delete;
  PhonemeLinesIngest& operator=(const PhonemeLinesIngest&) = delete;

  // Starts the reader thread. Throws std::logic_error if called twice.
  void start();
  // Joins the reader thread (at most ~100 ms). Idempotent.
  void stop() noexcept;

  // True once the input ended (end of file, or a read error) and every line was handled.
  bool eof() const noexcept { return eof_.load(); }
  std::uint64_t bad_lines() const noexcept { return bad_.load(); }

 private:
  void run();
  void handle(std::string_view line);

  int fd_;
  StreamInput& input_;
  std::string origin_;
  BadLineHandler on_bad_line_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> eof_{false};
  std::atomic<std::uint64_t> bad_{0};
  std::uint64_t line_number_ = 0;  // reader thread only
};

}  // namespace jali::engine
