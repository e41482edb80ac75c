#include "runtime/live/phoneme_lines_ingest.h"

#include <poll.h>
#include <unistd.h>

#include <stdexcept>
#include <utility>

#include "runtime/formats/phoneme_events_jsonl.h"

namespace jali::engine {

std::string decode_live_phoneme_line(std::string_view line, LinePhonemes& out) {
  out.count = 0;
  PhonemeEventLine parsed;
  std::string error = parse_phoneme_event_line(line, parsed);
  if (!error.empty() || !parsed.is_event) return error;
  // The parser refuses a phoneme with a word text but no word_index, so the index is the word.
  const std::uint32_t word =
      parsed.word_index ? static_cast<std::uint32_t>(*parsed.word_index) : PhonemeEvent::kNoWord;
  for (int i = 0; i < parsed.count; ++i) {
    PhonemeEvent e = parsed.events[static_cast<std::size_t>(i)];
    const bool pause = e.phoneme == Phoneme::Silence || e.phoneme == Phoneme::Breath;
    if (!pause) {
      e.word = word;
      e.word_first = parsed.word_first.value_or(false) && i == 0;
      e.word_last = parsed.word_last.value_or(false) && i == parsed.count - 1;
    }
    out.events[static_cast<std::size_t>(out.count++)] = e;
  }
  return {};
}

PhonemeLinesIngest::PhonemeLinesIngest(int fd, StreamInput& input, std::string origin,
                                       BadLineHandler on_bad_line)
    : fd_(fd), input_(input), origin_(std::move(origin)), on_bad_line_(std::move(on_bad_line)) {}

PhonemeLinesIngest::~PhonemeLinesIngest() { stop(); }

void PhonemeLinesIngest::start() {
  if (thread_.joinable()) throw std::logic_error("PhonemeLinesIngest::start called twice");
  thread_ = std::thread([this] { run(); });
}

void PhonemeLinesIngest::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void PhonemeLinesIngest::handle(std::string_view line) {
  ++line_number_;
  LinePhonemes decoded;
  const std::string error = decode_live_phoneme_line(line, decoded);
  if (!error.empty()) {
    bad_.fetch_add(1);
    if (on_bad_line_) on_bad_line_(origin_ + ":" + std::to_string(line_number_) + ": " + error);
    return;
  }
  for (int i = 0; i < decoded.count; ++i)
    input_.push_phoneme(decoded.events[static_cast<std::size_t>(i)], 0);  // full queue: dropped, counted
}

void PhonemeLinesIngest::run() {
  std::string pending;
  char buf[4096];
  while (!stop_.load()) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) break;  // end of input (or an error: the same for us)
    pending.append(buf, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl; (nl = pending.find('\n', start)) != std::string::npos; start = nl + 1)
      handle(std::string_view(pending).substr(start, nl - start));
    pending.erase(0, start);
  }
  if (!pending.empty() && !stop_.load()) handle(pending);
  eof_.store(true);
}

}  // namespace jali::engine
