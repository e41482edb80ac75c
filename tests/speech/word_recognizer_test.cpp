// Offline word recognition and the audio-only phoneme source: words with times, posteriors and
// dictionary pronunciations; contiguous aligned speech for every corpus file; the piece cuts of
// long clips; clear errors without the model.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "support/pocketsphinx_test_corpus.h"
#include "runtime/speech/pocketsphinx_scoring.h"
#include "runtime/speech/speech_from_audio.h"
#include "runtime/speech/word_recognizer.h"

using namespace jali;
using namespace jali::speech;

namespace {

// CMUdict's 39 phones, without stress digits (the dictionary shipped has none).
const std::set<std::string> kCmuPhones = {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D",  "DH",
                                          "EH", "ER", "EY", "F",  "G",  "HH", "IH", "IY", "JH", "K",
                                          "L",  "M",  "N",  "NG", "OW", "OY", "P",  "R",  "S",  "SH",
                                          "T",  "TH", "UH", "UW", "V",  "W",  "Y",  "Z",  "ZH"};

void require_contiguous(const AlignedSpeech& s, double duration) {
  REQUIRE_FALSE(s.phonemes.empty());
  CHECK(s.phonemes.front().start.seconds == 0.0);
  for (std::size_t i = 1; i < s.phonemes.size(); ++i) REQUIRE(s.phonemes[i].start == s.phonemes[i - 1].end);
  for (const auto& e : s.phonemes) REQUIRE(e.end > e.start);
  CHECK(s.phonemes.back().end.seconds == Approx(duration).margin(1e-9));
  for (const auto& e : s.phonemes)
    if (e.word != PhonemeEvent::kNoWord) REQUIRE(e.word < s.words.size());
}

}  // namespace

TEST_CASE("word recognizer: words of the bilabial sentence with times, posteriors, pronunciations",
          "[speech][words]") {
  const AudioClip clip = test::corpus_clip("festival_kal_bilabial");
  WordRecognizer recognizer;
  CHECK(recognizer.vocabulary_size() > 9000);  // of the 10 000 most probable, those the dictionary has
  CHECK(recognizer.vocabulary_size() <= 10000);
  std::vector<double> fractions;
  const auto words = recognizer.recognize(clip, [&](std::string_view stage, double f) {
    CHECK(stage == "recognizing words");
    fractions.push_back(f);
  });
  REQUIRE(words.size() >= 4);
  std::set<std::string> texts;
  double last_end = 0.0;
  for (const auto& w : words) {
    texts.insert(w.text);
    CHECK(w.start.seconds >= last_end - 1e-9);
    CHECK(w.end > w.start);
    CHECK(w.end.seconds <= clip.duration_seconds() + 0.02);
    CHECK(w.posterior >= 0.0);
    CHECK(w.posterior <= 1.0);
    REQUIRE_FALSE(w.phones.empty());
    for (const auto& p : w.phones) CHECK(kCmuPhones.contains(p));
    last_end = w.end.seconds;
  }
  // "Bob bought my mom a pumpkin pie." ("pumpkin" is not among the 10 000 words).
  CHECK(texts.contains("bob"));
  CHECK(texts.contains("my"));
  REQUIRE(fractions.size() == 2);  // one piece: start and end
  CHECK(fractions.front() == 0.0);
  CHECK(fractions.back() == 1.0);
}

TEST_CASE("word recognizer: silence has no words", "[speech][words]") {
  AudioClip silence;
  silence.sample_rate = 16000;
  silence.samples.assign(32000, 0.0f);
  WordRecognizer recognizer;
  CHECK(recognizer.recognize(silence).empty());
  CHECK(recognizer.recognize(AudioClip{}).empty());
}

TEST_CASE("word recognizer: long clips are cut at their quietest stretch", "[speech][words]") {
  // 100 s of a loud tone with a 400 ms gap every 7 s: cuts fall inside gaps, pieces <= 30 s.
  std::vector<std::int16_t> pcm(16000 * 100);
  for (std::size_t i = 0; i < pcm.size(); ++i) {
    const double t = static_cast<double>(i) / 16000.0;
    const bool gap = std::fmod(t, 7.0) > 6.6;
    pcm[i] = gap ? 0 : static_cast<std::int16_t>(8000.0 * std::sin(2.0 * M_PI * 220.0 * t));
  }
  const auto cuts = utterance_cuts(pcm, 30.0);
  REQUIRE(cuts.size() >= 4);
  CHECK(cuts.front() == 0);
  for (std::size_t i = 1; i < cuts.size(); ++i) {
    CHECK(cuts[i] - cuts[i - 1] <= 30u * 16000u);
    const double t = static_cast<double>(cuts[i]) / 16000.0;
    CHECK(std::fmod(t, 7.0) > 6.6);  // inside a gap
  }
  CHECK(pcm.size() - cuts.back() <= 30u * 16000u);
  CHECK(utterance_cuts(std::vector<std::int16_t>(16000 * 10), 30.0).size() == 1);
}

TEST_CASE("speech from audio: contiguous aligned speech for every corpus file", "[speech][words][corpus]") {
  const auto corpus = test::load_corpus();
  std::size_t ref = 0, errors = 0;
  for (const auto& u : corpus) {
    INFO(u.name);
    std::vector<std::string> stages;
    const SpeechFromAudio r = speech_from_audio(u.clip, {}, [&](std::string_view s, double) {
      if (stages.empty() || stages.back() != s) stages.emplace_back(s);
    });
    require_contiguous(r.speech, u.clip.duration_seconds());
    CHECK(r.speech.notation == "arpabet");
    CHECK(r.aligned);
    CHECK(std::find(stages.begin(), stages.end(), "recognizing words") != stages.end());
    CHECK(std::find(stages.begin(), stages.end(), "aligning") != stages.end());
    const auto e = edit_distance(phone_string(u.truth), phone_string(r.speech));
    ref += e.reference;
    errors += e.substitutions + e.deletions + e.insertions;
  }
  // Phone error rate of the whole chain on the dev corpus (docs/recognition.md, "Audio only").
  const double per = static_cast<double>(errors) / static_cast<double>(ref);
  std::printf("\naudio only: phone error rate %.1f %% over %zu reference phones\n", 100.0 * per, ref);
  CHECK(per < 0.6);
}

TEST_CASE("speech from audio: the allphone source alone", "[speech][words]") {
  const AudioClip clip = test::corpus_clip("flite_slt_fricative");
  AudioOnlyConfig config;
  config.source = AudioOnlySource::Phones;
  const SpeechFromAudio r = speech_from_audio(clip, config);
  require_contiguous(r.speech, clip.duration_seconds());
  CHECK(r.speech.words.empty());
  CHECK(r.words.empty());
  for (const auto& e : r.speech.phonemes) CHECK_FALSE(e.stress_known);  // allphone knows no stress
  double score = 0.0;
  const AlignedSpeech again = recognize_phones_offline(clip, {}, config.phone_language_weight, &score);
  CHECK(again.phonemes.size() == r.speech.phonemes.size());
  CHECK(score < 0.0);
}

TEST_CASE("speech from audio: a missing model file is one clear error naming it", "[speech][words]") {
  const AudioClip clip = test::corpus_clip("espeak_bilabial");
  for (int missing = 0; missing < 3; ++missing) {
    AudioOnlyConfig config;
    std::string path;
    if (missing == 0) path = config.words.model.acoustic_model = "/nonexistent/en-us";
    if (missing == 1) path = config.words.model.word_lm = "/nonexistent/en-us.lm.bin";
    if (missing == 2) path = config.words.model.dictionary = "/nonexistent/cmudict-en-us.dict";
    INFO(path);
    try {
      speech_from_audio(clip, config);
      FAIL("ran without " << path);
    } catch (const RecognizerError& e) {
      CHECK(std::string(e.what()).find(path) != std::string::npos);
      CHECK(std::string(e.what()).find("not found") != std::string::npos);
    }
  }
}
