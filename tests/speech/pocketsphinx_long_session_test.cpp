// The live recognizer over a stream of several minutes: the dev corpus utterances joined with
// pauses, eight rounds in changing order (about 3 minutes), fed in 10 ms blocks to one recognizer,
// which restarts its search in a pause every ~20 s. A restart must change neither when events
// become available (lag = available - phoneme end: median and p90 after the first restart equal
// those before) nor where they are (frame agreement with the TextGrids at least 95 % of that of the
// same utterances recognized one by one).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "analysis/resampler.h"
#include "support/pocketsphinx_test_corpus.h"
#include "runtime/speech/pocketsphinx_recognizer.h"
#include "runtime/speech/pocketsphinx_scoring.h"

using namespace jali;
using namespace jali::speech;

namespace {

constexpr int kRate = 16000;         // every utterance is resampled to one rate to be joined
constexpr std::size_t kBlock = 160;  // 10 ms
constexpr double kFrame = 0.01;      // scoring frames
constexpr int kRounds = 8;

std::vector<float> to_16k(const AudioClip& clip) {
  StreamingResampler r(clip.sample_rate, kRate);
  std::vector<float> out;
  r.process(clip.samples, out);
  r.finish(out);
  return out;
}

struct Recognized {
  std::vector<TimedPhonemeEvent> events;
  std::vector<double> restarts;  // media times at which the search restarted
};

Recognized recognize(std::span<const float> audio) {
  RecognizerConfig config;
  config.sample_rate = kRate;
  PhoneRecognizer r(config);
  Recognized out;
  for (std::size_t i = 0; i < audio.size(); i += kBlock) {
    const auto utterances = r.counters().utterances;
    r.process(audio.subspan(i, std::min(kBlock, audio.size() - i)));
    if (r.counters().utterances != utterances) out.restarts.push_back(r.audio_time().seconds);
    r.pop_events(out.events);
  }
  r.finish();
  r.pop_events(out.events);
  return out;
}

// `events` shifted by `offset` seconds, appended to `into` (no words: only the phonemes count).
void append_shifted(AlignedSpeech& into, std::span<const PhonemeEvent> events, double offset) {
  for (PhonemeEvent e : events) {
    e.start = MediaTime{e.start.seconds + offset};
    e.end = MediaTime{e.end.seconds + offset};
    into.phonemes.push_back(e);
  }
}

std::vector<PhonemeEvent> untimed(const std::vector<TimedPhonemeEvent>& timed) {
  std::vector<PhonemeEvent> out;
  for (const auto& t : timed) out.push_back(t.event);
  return out;
}

struct Lags {
  std::vector<double> ms;
  double p50() const { return quantile(ms, 0.5); }
  double p90() const { return quantile(ms, 0.9); }
};

}  // namespace

TEST_CASE("recognizer: a stream of several minutes keeps event timing and accuracy across restarts",
          "[speech][recognizer][corpus][long]") {
  const auto corpus = jali::test::load_corpus();
  REQUIRE(corpus.size() == 7);
  std::vector<std::vector<float>> parts;
  for (const auto& u : corpus) parts.push_back(to_16k(u.clip));

  // The joined stream: 0.5 s of silence, then each round's utterances in a rotated, strided order
  // with 0.6-1.5 s pauses between them. Ground truth and the one-by-one recognitions are laid on
  // the same time line; frames outside the utterances are not scored.
  std::vector<float> joined(kRate / 2, 0.0f);
  AlignedSpeech truth, alone;
  std::vector<std::pair<std::size_t, std::size_t>> spans;  // scored 10 ms frames [first, last)
  std::vector<std::vector<PhonemeEvent>> alone_events(parts.size());
  for (std::size_t p = 0; p < parts.size(); ++p) alone_events[p] = untimed(recognize(parts[p]).events);
  int k = 0;
  for (int round = 0; round < kRounds; ++round) {
    for (std::size_t i = 0; i < parts.size(); ++i, ++k) {
      const std::size_t p = (round + 3 * i) % parts.size();
      const double offset = static_cast<double>(joined.size()) / kRate;
      append_shifted(truth, corpus[p].truth.phonemes, offset);
      append_shifted(alone, alone_events[p], offset);
      joined.insert(joined.end(), parts[p].begin(), parts[p].end());
      spans.emplace_back(
          static_cast<std::size_t>(std::ceil(offset / kFrame)),
          static_cast<std::size_t>(std::floor(static_cast<double>(joined.size()) / kRate / kFrame)));
      const double pause = 0.6 + 0.1 * ((k * 7) % 10);
      joined.insert(joined.end(), static_cast<std::size_t>(pause * kRate), 0.0f);
    }
  }
  const double duration = static_cast<double>(joined.size()) / kRate;
  truth.duration = alone.duration = MediaTime{duration};
  REQUIRE(duration > 150.0);

  const Recognized run = recognize(joined);
  AlignedSpeech together;
  together.duration = MediaTime{duration};
  together.phonemes = untimed(run.events);
  REQUIRE(run.restarts.size() >= 5);  // every ~20 s, in a pause

  // (a) Timing: lag of the spoken phonemes before the first restart and after it.
  Lags before, after;
  for (const auto& t : run.events) {
    if (t.event.phoneme == Phoneme::Silence) continue;
    const double lag = 1000.0 * (t.available - t.event.end);
    if (t.event.end.seconds <= run.restarts.front())
      before.ms.push_back(lag);
    else if (t.event.start.seconds >= run.restarts.front())
      after.ms.push_back(lag);
  }
  std::printf(
      "long session: %.1f s, %zu restarts (first at %.2f s); lag of spoken phonemes before the first "
      "restart p50 %.0f ms p90 %.0f ms (%zu), after p50 %.0f ms p90 %.0f ms (%zu)\n",
      duration, run.restarts.size(), run.restarts.front(), before.p50(), before.p90(), before.ms.size(),
      after.p50(), after.p90(), after.ms.size());
  REQUIRE(before.ms.size() >= 50);
  CHECK(std::abs(after.p50() - before.p50()) <= 15.0);
  CHECK(std::abs(after.p90() - before.p90()) <= 30.0);
  // An event is known after its end, never before: a restart dates no event back.
  std::size_t early = 0;
  for (const auto& t : run.events) early += t.available.seconds < t.event.end.seconds - 1e-9 ? 1 : 0;
  CHECK(early == 0);

  // (b) Accuracy: Rhubarb shapes per 10 ms frame inside the utterances.
  const auto ref = frame_rhubarb_shapes(truth, kFrame);
  const auto hyp_together = frame_rhubarb_shapes(together, kFrame);
  const auto hyp_alone = frame_rhubarb_shapes(alone, kFrame);
  std::size_t frames = 0, hits_together = 0, hits_alone = 0;
  for (const auto& [first, last] : spans)
    for (std::size_t f = first; f < last && f < ref.size(); ++f) {
      ++frames;
      hits_together += f < hyp_together.size() && hyp_together[f] == ref[f] ? 1 : 0;
      hits_alone += f < hyp_alone.size() && hyp_alone[f] == ref[f] ? 1 : 0;
    }
  const double together_rate = static_cast<double>(hits_together) / static_cast<double>(frames);
  const double alone_rate = static_cast<double>(hits_alone) / static_cast<double>(frames);
  std::printf("long session: Rhubarb frame agreement joined %.1f %%, one by one %.1f %% (%zu frames)\n",
              100.0 * together_rate, 100.0 * alone_rate, frames);
  CHECK(together_rate >= 0.95 * alone_rate);
}
