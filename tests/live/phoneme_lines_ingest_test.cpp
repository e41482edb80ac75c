// JSON lines of phoneme events into a live stream (`jali live --phonemes-from stdin`): each
// line decodes on its own (word and flags as it states them), and the reader thread pushes
// every event of a good line into the stream, reports each bad line once and notices the end
// of its input.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "runtime/engine/engine.h"
#include "runtime/live/phoneme_lines_ingest.h"

using namespace jali;
using namespace std::chrono_literals;

TEST_CASE("a live line's phonemes take its word_index and the word flags it states", "[live][stdin]") {
  engine::LinePhonemes d;
  auto one = [&](const std::string& line) {
    INFO(line);
    REQUIRE(engine::decode_live_phoneme_line(line, d).empty());
    REQUIRE(d.count == 1);
    return d.events[0];
  };
  const PhonemeEvent a =
      one(R"({"phoneme":"HH","start":0.0,"end":0.1,"word":"hello","word_index":3,"word_first":true})");
  const PhonemeEvent b =
      one(R"({"phoneme":"AH0","start":0.1,"end":0.2,"word":"hello","word_index":3,"word_last":true})");
  const PhonemeEvent pause = one(R"({"phoneme":"sil","start":0.2,"end":0.3,"word":"hello","word_index":3})");
  const PhonemeEvent none = one(R"({"phoneme":"M","start":0.5,"end":0.6})");
  CHECK(a.word == 3);
  CHECK(a.word_first);
  CHECK_FALSE(a.word_last);
  CHECK(b.word == 3);
  CHECK_FALSE(b.word_first);
  CHECK(b.word_last);
  CHECK(pause.word == PhonemeEvent::kNoWord);
  CHECK_FALSE(pause.word_first);
  CHECK(none.word == PhonemeEvent::kNoWord);

  CHECK(engine::decode_live_phoneme_line("", d).empty());
  CHECK(d.count == 0);
  CHECK(engine::decode_live_phoneme_line("# a comment", d).empty());
  CHECK(d.count == 0);
  CHECK_FALSE(engine::decode_live_phoneme_line(R"({"phoneme":"XX","start":0.6,"end":0.7})", d).empty());
  CHECK(d.count == 0);
  // A label that spells two phonemes gives two events sharing the line's interval; the stated
  // flags go to the word's first and last of them.
  REQUIRE(engine::decode_live_phoneme_line(
              R"({"phoneme":"A@","notation":"espeak","start":1.0,"end":1.2,"word":"are","word_index":4,)"
              R"("word_first":true,"word_last":true})",
              d)
              .empty());
  REQUIRE(d.count == 2);
  CHECK(d.events[0].end == d.events[1].start);
  CHECK(d.events[0].word_first);
  CHECK_FALSE(d.events[0].word_last);
  CHECK_FALSE(d.events[1].word_first);
  CHECK(d.events[1].word_last);
}

TEST_CASE("the lines ingest pushes good lines, reports bad ones and sees the end of its input",
          "[live][stdin]") {
  engine::Engine engine;
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = 16000;
  sc.pipeline.latency = 0.04;
  const auto id = engine.add_stream(sc);
  int fds[2];
  REQUIRE(::pipe(fds) == 0);

  std::mutex mutex;
  std::vector<std::string> reports;
  engine::PhonemeLinesIngest ingest(fds[0], engine.input(id), "stdin", [&](const std::string& m) {
    std::lock_guard lock(mutex);
    reports.push_back(m);
  });
  ingest.start();
  const std::string lines =
      "{\"phoneme\":\"HH\",\"start\":0.0,\"end\":0.1,\"word\":\"hi\",\"word_index\":0}\n"
      "\n"
      "not json\n"
      "{\"phoneme\":\"A@\",\"notation\":\"espeak\",\"start\":0.1,\"end\":0.3}\n"
      "{\"phoneme\":\"AY1\",\"start\":0.3,\"end\":0.4}";  // the last line has no line break
  REQUIRE(::write(fds[1], lines.data(), lines.size()) == static_cast<ssize_t>(lines.size()));
  ::close(fds[1]);
  for (int i = 0; i < 500 && !ingest.eof(); ++i) std::this_thread::sleep_for(10ms);
  REQUIRE(ingest.eof());
  ingest.stop();
  ::close(fds[0]);

  CHECK(engine.input(id).phonemes().pushed() == 4);  // HH, AA + r, AY
  CHECK(ingest.bad_lines() == 1);
  REQUIRE(reports.size() == 1);
  CHECK(reports[0].rfind("stdin:3: expected one JSON object per line", 0) == 0);
}

TEST_CASE("the lines ingest stops promptly while its input stays open", "[live][stdin]") {
  engine::Engine engine;
  engine::StreamConfig sc;
  sc.pipeline.sample_rate = 16000;
  sc.pipeline.latency = 0.04;
  const auto id = engine.add_stream(sc);
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  {
    engine::PhonemeLinesIngest ingest(fds[0], engine.input(id), "stdin", nullptr);
    ingest.start();
    CHECK_THROWS_AS(ingest.start(), std::logic_error);
    std::this_thread::sleep_for(20ms);
    const auto t0 = std::chrono::steady_clock::now();
    ingest.stop();
    CHECK(std::chrono::steady_clock::now() - t0 < 1s);
  }
  ::close(fds[0]);
  ::close(fds[1]);
}
