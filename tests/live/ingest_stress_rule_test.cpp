// A stress stated beside a phoneme label means the same over OSC as in JSON lines
// (coarticulation/stated_stress.h): liblo's oscsend sends each case as a real /jali/phoneme
// packet to an OscListener, and the same label and stress go through the JSON-lines parser.
// Both must give the same phoneme and stress, or both refuse it (OSC: bad_values).
#include <catch2/catch.hpp>

#include <mutex>
#include <string>
#include <vector>

#include "coarticulation/notation.h"
#include "net/osc_listener.h"
#include "runtime/formats/phoneme_events_jsonl.h"
#include "support/child_process.h"

using namespace jali;
using namespace std::chrono_literals;

namespace {

struct Recorder final : net::IngestSink {
  std::mutex mu;
  std::vector<net::IngestPhoneme> phonemes;
  void on_phoneme(const net::IngestPhoneme& p) noexcept override {
    std::lock_guard l(mu);
    phonemes.push_back(p);
  }
  void on_control(const net::IngestControl&) noexcept override {}
  std::size_t size() {
    std::lock_guard l(mu);
    return phonemes.size();
  }
};

int oscsend(std::uint16_t port, const std::vector<std::string>& args) {
  std::vector<std::string> argv{"oscsend", "127.0.0.1", std::to_string(port)};
  argv.insert(argv.end(), args.begin(), args.end());
  test::Child c(argv);
  return c.wait(5000ms);
}

struct Case {
  bool apple;         // /jali/phoneme/apple and "notation": "apple"
  std::string label;
  int stress;
  bool accepted;
  Phoneme phoneme;    // when accepted
  Stress expected;
};

}  // namespace

TEST_CASE("OSC /jali/phoneme applies a stated stress by the JSON-lines rule", "[ingest][oscsend][stress]") {
  const Case cases[] = {
      // ARPAbet without a digit: spelled again with the stated one (AH1 is the strut UX).
      {false, "AH", 1, true, Phoneme::UX, Stress::Primary},
      {false, "AH", 0, true, Phoneme::AX, Stress::None},
      {false, "AH", 2, true, Phoneme::UX, Stress::Secondary},
      {false, "IY", 1, true, Phoneme::IY, Stress::Primary},
      // A digit in the label must agree with the stated stress.
      {false, "AH1", 1, true, Phoneme::UX, Stress::Primary},
      {false, "AH1", 0, false, Phoneme::Silence, Stress::None},
      {false, "AA0", 2, false, Phoneme::Silence, Stress::None},
      // Consonants and pauses take 0 only.
      {false, "T", 0, true, Phoneme::t, Stress::None},
      {false, "T", 1, false, Phoneme::Silence, Stress::None},
      {false, "sil", 2, false, Phoneme::Silence, Stress::None},
      // Table 4 symbols: the vowel takes the stress; a consonant refuses one.
      {true, "UX", 1, true, Phoneme::UX, Stress::Primary},
      {true, "t", 2, false, Phoneme::Silence, Stress::None},
  };
  Recorder rec;
  net::OscListener listener(net::ListenerConfig::loopback(0), rec);
  const std::uint16_t port = listener.local_endpoint().port();
  std::size_t accepted = 0, refused = 0;
  for (const Case& c : cases) {
    INFO((c.apple ? "apple " : "arpabet ") << c.label << " stress " << c.stress);
    // OSC: a real packet from a third-party sender.
    const std::size_t before = rec.size();
    REQUIRE(oscsend(port, {c.apple ? "/jali/phoneme/apple" : "/jali/phoneme", "isffi", "0", c.label, "1.0", "1.2",
                           std::to_string(c.stress)}) == 0);
    c.accepted ? ++accepted : ++refused;
    REQUIRE(test::eventually([&] {
      return listener.counters().phonemes == accepted && listener.counters().bad_values == refused;
    }));
    // JSON lines: the same label and stress.
    PhonemeEventLine line;
    const std::string json = std::string("{\"phoneme\":\"") + c.label + "\",\"start\":1.0,\"end\":1.2,\"stress\":" +
                             std::to_string(c.stress) + (c.apple ? ",\"notation\":\"apple\"}" : "}");
    const std::string error = parse_phoneme_event_line(json, line);
    INFO("JSON: " << (error.empty() ? "accepted" : error));
    CHECK(error.empty() == c.accepted);
    if (!c.accepted) {
      CHECK(rec.size() == before);
      continue;
    }
    REQUIRE(rec.size() == before + 1);
    std::lock_guard l(rec.mu);
    const PhonemeEvent& osc = rec.phonemes.back().event;
    CHECK(osc.phoneme == c.phoneme);
    CHECK(osc.stress == c.expected);
    REQUIRE(line.count == 1);
    CHECK(line.events[0].phoneme == osc.phoneme);
    CHECK(line.events[0].stress == osc.stress);
  }
  // -1 (or no stress argument) keeps the label's own: AH is AX, AH1 is UX with primary stress.
  REQUIRE(oscsend(port, {"/jali/phoneme", "isffi", "0", "AH", "1.0", "1.2", "-1"}) == 0);
  REQUIRE(oscsend(port, {"/jali/phoneme", "isff", "0", "AH1", "1.0", "1.2"}) == 0);
  REQUIRE(test::eventually([&] { return listener.counters().phonemes == accepted + 2; }));
  std::lock_guard l(rec.mu);
  const auto n = rec.phonemes.size();
  CHECK(rec.phonemes[n - 2].event.phoneme == Phoneme::AX);
  CHECK(rec.phonemes[n - 1].event.phoneme == Phoneme::UX);
  CHECK(rec.phonemes[n - 1].event.stress == Stress::Primary);
  CHECK(listener.counters().bad_values == refused);
  CHECK(listener.counters().bad_arguments == 0);
}
