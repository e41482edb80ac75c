// Cloud TTS relays (runtime/speech/cloud_tts_relay.h): Azure viseme events and Polly speech marks
// -> phoneme class events, on hand-written samples of the vendors' formats (tests/data/cloud_tts).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/speech/cloud_tts_relay.h"
#include "runtime/speech/cloud_tts_viseme_tables.h"
#include "support/test_data.h"

using namespace jali;

namespace {
const std::string kData = jali::test::test_data("cloud_tts/");
// The bilabial starts of the corpus sentence (espeak_bilabial.TextGrid, rounded to ms).
const std::vector<double> kBilabialStarts = {0.0,   0.181, 0.265, 0.536, 0.652, 0.838,
                                             0.933, 1.069, 1.144, 1.492};

std::vector<double> bilabial_starts(const AlignedSpeech& s) {
  std::vector<double> v;
  for (const auto& p : s.phonemes)
    if (is(p.phoneme, kBilabial)) v.push_back(p.start.seconds);
  return v;
}

void check_contiguous(const AlignedSpeech& s) {
  REQUIRE_FALSE(s.phonemes.empty());
  CHECK(s.phonemes.front().start.seconds == 0.0);
  for (std::size_t i = 1; i < s.phonemes.size(); ++i) CHECK(s.phonemes[i].start == s.phonemes[i - 1].end);
  CHECK(s.phonemes.back().end == s.duration);
}
}  // namespace

TEST_CASE("cloud relay: Polly speech marks give phonemes, words and stress") {
  CloudRelayOptions o;
  o.duration = 1.849252;  // the audio's length
  const auto r = read_cloud_visemes(kData + "polly_bob.jsonl", CloudTtsFormat::Polly, o);
  CHECK(r.events == 22);
  CHECK(r.same_time == 0);
  const AlignedSpeech& s = r.speech;
  CHECK(s.notation == "polly-viseme");
  check_contiguous(s);
  CHECK(s.duration.seconds == Approx(1.849252));
  const auto starts = bilabial_starts(s);
  REQUIRE(starts.size() == kBilabialStarts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) CHECK(starts[i] == Approx(kBilabialStarts[i]).margin(1e-9));
  for (const auto& p : s.phonemes)
    if (is(p.phoneme, kBilabial)) CHECK(p.phoneme == Phoneme::p);  // the class's representative

  REQUIRE(s.words.size() == 7);
  CHECK(s.words[0].text == "Bob");
  CHECK(s.words[5].text == "pumpkin");
  CHECK(s.words[2].destressed);  // my
  CHECK(s.words[4].destressed);  // a
  CHECK(s.words[5].start.seconds == Approx(0.933));
  CHECK(s.words[5].end.seconds == Approx(1.492));
  // One stressed vowel per content word, none in function words. The heuristic takes the longest
  // vowel: in "pumpkin" that is the i at 1.364 (58 ms) rather than the truly stressed E at 1.014
  // (55 ms): the limit of guessing stress from durations, documented in docs/tts.md.
  std::vector<int> stressed(s.words.size(), 0);
  for (const auto& p : s.phonemes)
    if (p.stress == Stress::Primary) {
      REQUIRE(p.word < s.words.size());
      CHECK(is(p.phoneme, kVowel));
      ++stressed[p.word];
      if (p.word == 5u) {
        CHECK(p.phoneme == Phoneme::IY);
        CHECK(p.start.seconds == Approx(1.364));
      }
    }
  CHECK(stressed == std::vector<int>{1, 1, 0, 1, 0, 1, 1});
  // The final sil is a pause, outside every word.
  CHECK(s.phonemes.back().phoneme == Phoneme::Silence);
  CHECK(s.phonemes.back().word == PhonemeEvent::kNoWord);
}

TEST_CASE("cloud relay: Azure viseme ids in 100-ns ticks") {
  const auto r = read_cloud_visemes(kData + "azure_bob.jsonl", CloudTtsFormat::Azure);
  CHECK(r.events == 23);
  CHECK(r.same_time == 1);  // viseme 0 at offset 0, replaced at once by 21
  const AlignedSpeech& s = r.speech;
  CHECK(s.notation == "azure-viseme");
  check_contiguous(s);
  // No duration given: the final silence lasts kLastEventSeconds.
  CHECK(s.duration.seconds == Approx(1.842 + kLastEventSeconds));
  const auto starts = bilabial_starts(s);
  REQUIRE(starts.size() == kBilabialStarts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) CHECK(starts[i] == Approx(kBilabialStarts[i]).margin(1e-9));
  CHECK(s.words.empty());
  for (const auto& p : s.phonemes) {
    CHECK(p.stress == Stress::None);
    CHECK(p.word == PhonemeEvent::kNoWord);
  }
  // The two relays agree on every consonant class of the sentence.
  const auto polly = read_cloud_visemes(kData + "polly_bob.jsonl", CloudTtsFormat::Polly).speech;
  REQUIRE(polly.phonemes.size() == s.phonemes.size());
  for (std::size_t i = 0; i < s.phonemes.size(); ++i)
    if (!is(s.phonemes[i].phoneme, kVowel)) CHECK(s.phonemes[i].phoneme == polly.phonemes[i].phoneme);
}

TEST_CASE("cloud relay: every viseme id and value has a representative phoneme") {
  for (std::size_t id = 0; id < cloud_tts::kAzureVisemes.size(); ++id) {
    CHECK(cloud_tts::kAzureVisemes[id].id == static_cast<int>(id));
    const std::string line = "{\"AudioOffset\": 1000000, \"VisemeId\": " + std::to_string(id) + "}";
    const auto r = relay_cloud_visemes(line, CloudTtsFormat::Azure, "t");
    CHECK(r.speech.phonemes.back().phoneme == cloud_tts::kAzureVisemes[id].phoneme);
  }
  CHECK(cloud_tts::kAzureVisemes[21].phoneme == Phoneme::p);
  CHECK(cloud_tts::kAzureVisemes[0].phoneme == Phoneme::Silence);
  for (const auto& row : cloud_tts::kPollyVisemes) {
    const std::string line = "{\"time\":100,\"type\":\"viseme\",\"value\":\"" + std::string(row.value) + "\"}";
    const auto r = relay_cloud_visemes(line, CloudTtsFormat::Polly, "t");
    CHECK(r.speech.phonemes.back().phoneme == row.phoneme);
  }
  // camelCase from the JavaScript SDK, a BOM, CRLF and blank lines are fine.
  const auto r = relay_cloud_visemes("\xEF\xBB\xBF{\"audioOffset\": 0, \"visemeId\": 18}\r\n\r\n{\"audioOffset\": 500000, \"visemeId\": 0}\r\n",
                                     CloudTtsFormat::Azure, "t");
  REQUIRE(r.speech.phonemes.size() == 2);
  CHECK(r.speech.phonemes[0].phoneme == Phoneme::f);
  CHECK(r.speech.phonemes[0].end.seconds == Approx(0.05));
}

TEST_CASE("cloud relay: bad input is a clear error naming file and line") {
  auto azure = [](const std::string& t) { return relay_cloud_visemes(t, CloudTtsFormat::Azure, "v.jsonl"); };
  auto polly = [](const std::string& t) { return relay_cloud_visemes(t, CloudTtsFormat::Polly, "m.jsonl"); };
  CHECK_THROWS_WITH(azure("{\"AudioOffset\": 0, \"VisemeId\": 22}"),
                    "v.jsonl:1: VisemeId 22 is not an Azure viseme id (0..21)");
  CHECK_THROWS_WITH(azure("{\"AudioOffset\": 0, \"VisemeId\": 1}\n{\"VisemeId\": 2}"),
                    "v.jsonl:2: expected a number for \"AudioOffset\"");
  CHECK_THROWS_WITH(azure("{\"AudioOffset\": -5, \"VisemeId\": 1}"),
                    "v.jsonl:1: \"AudioOffset\" must be a finite number >= 0");
  CHECK_THROWS_WITH(azure("{\"AudioOffset\": 10, \"VisemeId\": 1.5}"), "v.jsonl:1: expected an integer \"VisemeId\"");
  CHECK_THROWS_WITH(azure("{\"AudioOffset\": 100, \"VisemeId\": 1}\n{\"AudioOffset\": 50, \"VisemeId\": 2}"),
                    "v.jsonl:2: event time goes back (events must be in time order)");
  CHECK_THROWS_WITH(azure("[1,2]"), "v.jsonl:1: expected a JSON object");
  CHECK_THROWS_WITH(azure("{\"AudioOffset\": 0,"), Catch::StartsWith("v.jsonl:1: expected one JSON object per line"));
  CHECK_THROWS_WITH(polly("{\"time\":0,\"type\":\"viseme\",\"value\":\"x\"}"),
                    Catch::StartsWith("m.jsonl:1: \"x\" is not an en-US Polly viseme"));
  CHECK_THROWS_WITH(polly("{\"time\":0,\"type\":\"phoneme\",\"value\":\"x\"}"),
                    Catch::StartsWith("m.jsonl:1: unknown speech mark type \"phoneme\""));
  CHECK_THROWS_WITH(polly("{\"type\":\"viseme\",\"value\":\"p\"}"), "m.jsonl:1: expected a number for \"time\"");
  CloudRelayOptions o;
  o.duration = 0.5;
  CHECK_THROWS_WITH(relay_cloud_visemes("{\"time\":900,\"type\":\"viseme\",\"value\":\"p\"}", CloudTtsFormat::Polly, "m", o),
                    Catch::StartsWith("m:1: the last event is after the end of the audio"));
  CHECK_THROWS_WITH(read_cloud_visemes(kData + "missing.jsonl", CloudTtsFormat::Polly),
                    Catch::EndsWith("missing.jsonl: cannot open the file"));
  // Empty input: no events, an empty stream (not an error).
  const auto e = azure("");
  CHECK(e.events == 0);
  CHECK(e.speech.phonemes.empty());
  CHECK(parse_cloud_tts_format("Polly") == CloudTtsFormat::Polly);
  CHECK_FALSE(parse_cloud_tts_format("gcp").has_value());
}
