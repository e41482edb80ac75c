// The streaming preview (StreamingCoarticulator with preview on): a provisional frame shows
// every phoneme known so far, as a finish() at that point would; final frames are unchanged;
// later input replaces the preview.
#include <catch2/catch.hpp>

#include "coarticulation/coarticulator.h"
#include "random_speech.h"
#include "render_util.h"

using namespace jali;
using namespace jali::test;

TEST_CASE("preview: a vowel whose context is still unknown shows in provisional frames") {
  Seq s;
  s.pause(0.3).word("w:0.05 1UX:0.29 t:0.18").pause(0.4);
  const auto& table = VisemeTable::defaults();
  StreamingCoarticulator plain(ModelParams{}, table, 256, 256, /*preview=*/false);
  StreamingCoarticulator preview(ModelParams{}, table, 256, 256, /*preview=*/true);
  StreamingCoarticulator finished(ModelParams{}, table);
  // Known so far: the pause, w and UX (its next phoneme is not, so UX is not final).
  for (std::size_t i = 0; i < 3; ++i) {
    plain.push(s.events[i]);
    preview.push(s.events[i]);
    finished.push(s.events[i]);
  }
  finished.finish();  // what the preview must show: the same input, told that it ends here
  const MediaTime mid{0.3 + 0.05 + 0.15};  // inside UX
  Frame a, b, c;
  CHECK_FALSE(plain.sample(mid, 0.333f, 0.5f, a));
  CHECK_FALSE(preview.sample(mid, 0.333f, 0.5f, b));
  CHECK(finished.sample(mid, 0.333f, 0.5f, c));
  INFO("Uh without preview " << weight(a, Viseme::Uh) << ", with " << weight(b, Viseme::Uh));
  CHECK(weight(a, Viseme::Uh) == 0.0f);
  CHECK(weight(b, Viseme::Uh) > 0.9f);
  for (int v = 0; v < kVisemeCount; ++v)
    CHECK(b.visemes[static_cast<std::size_t>(v)] == Approx(c.visemes[static_cast<std::size_t>(v)]).margin(1e-6));
  CHECK(b.jaw == Approx(c.jaw).margin(1e-6));
}

TEST_CASE("preview: final frames and the finished stream are the same with and without it") {
  Seq s;
  s.word("b:0.06 1AA:0.2 b:0.07").pause(0.2).word("m:0.07 1AA:0.18 m:0.07").pause(0.5);
  const auto& table = VisemeTable::defaults();
  StreamingCoarticulator plain(ModelParams{}, table, 256, 256, false);
  StreamingCoarticulator preview(ModelParams{}, table, 256, 256, true);
  constexpr double fps = 60.0;
  std::uint64_t k = 0;
  std::size_t provisional = 0, compared = 0;
  for (const PhonemeEvent& e : s.events) {
    plain.push(e);
    preview.push(e);
    // Frames up to this event's end: some final, some provisional (what a look-ahead would show).
    for (; static_cast<double>(k) / fps < e.end.seconds; ++k) {
      Frame a, b;
      const MediaTime t{static_cast<double>(k) / fps};
      const bool fa = plain.sample(t, 0.333f, 0.5f, a);
      const bool fb = preview.sample(t, 0.333f, 0.5f, b);
      REQUIRE(fa == fb);
      if (!fa) {
        ++provisional;
        continue;
      }
      ++compared;
      for (int v = 0; v < kVisemeCount; ++v)
        CHECK(a.visemes[static_cast<std::size_t>(v)] == b.visemes[static_cast<std::size_t>(v)]);
    }
  }
  plain.finish();
  preview.finish();
  for (;; ++k) {
    const MediaTime t{static_cast<double>(k) / fps};
    if (t.seconds > s.events.back().end.seconds + 0.3) break;
    Frame a, b;
    CHECK(plain.sample(t, 0.333f, 0.5f, a));
    CHECK(preview.sample(t, 0.333f, 0.5f, b));
    ++compared;
    for (int v = 0; v < kVisemeCount; ++v)
      CHECK(a.visemes[static_cast<std::size_t>(v)] == b.visemes[static_cast<std::size_t>(v)]);
  }
  CHECK(provisional > 10);
  CHECK(compared >= 18);  // at least the 0.3 s sampled after finish()
}

TEST_CASE("preview: after the event ring has wrapped many times it still shows what a finish() would") {
  // max_pending 32: the ring holds 46 events, so 400 events wrap it eight times. The preview
  // copies only the events the solver can still read; a fresh coarticulator given every event
  // so far and then finished is what it must show.
  const std::vector<PhonemeEvent> events = random_speech(17, 120);
  REQUIRE(events.size() > 300);
  const auto& table = VisemeTable::defaults();
  constexpr std::size_t kPending = 32;
  StreamingCoarticulator preview(ModelParams{}, table, kPending, 256, true);
  std::size_t provisional = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    REQUIRE(preview.push(events[i]) == CoarticulationSolver::PushResult::Accepted);
    if (i % 7 != 0) continue;  // every 7th event: the reference costs a whole replay
    const MediaTime t{0.5 * (events[i].start.seconds + events[i].end.seconds)};
    Frame shown;
    if (preview.sample(t, 0.4f, 0.6f, shown)) continue;
    ++provisional;
    // Room for every pulse: the reference samples nothing until the end, so it prunes none.
    StreamingCoarticulator reference(ModelParams{}, table, kPending, 4096, false);
    for (std::size_t j = 0; j <= i; ++j) reference.push(events[j]);
    reference.finish();
    Frame want;
    REQUIRE(reference.sample(t, 0.4f, 0.6f, want));
    INFO("event " << i << " at " << t.seconds << " s");
    for (int v = 0; v < kVisemeCount; ++v)
      CHECK(shown.visemes[static_cast<std::size_t>(v)] == Approx(want.visemes[static_cast<std::size_t>(v)]).margin(1e-6));
    CHECK(shown.jaw == Approx(want.jaw).margin(1e-6));
  }
  CHECK(provisional > 20);
}

TEST_CASE("preview: tentative phonemes show in provisional frames only, and the next set replaces them") {
  Seq s;
  s.pause(0.3).word("m:0.08 1AA:0.25 p:0.08").pause(0.4);
  const auto& table = VisemeTable::defaults();
  StreamingCoarticulator c(ModelParams{}, table, 256, 256, /*preview=*/true);
  c.push(s.events[0]);  // only the pause is final
  const MediaTime in_m{0.3 + 0.04};
  Frame before, with_m, replaced, cleared;
  CHECK_FALSE(c.sample(in_m, 0.333f, 0.5f, before));
  CHECK(weight(before, Viseme::MBP) == 0.0f);

  // Heard: m, then the open vowel (ends at the audio decoded so far).
  PhonemeEvent m = s.events[1], open = s.events[2];
  open.end = MediaTime{open.start.seconds + 0.05};
  c.clear_tentative();
  c.add_tentative(m);
  c.add_tentative(open);
  CHECK(c.tentative_count() == 2);
  CHECK_FALSE(c.sample(in_m, 0.333f, 0.5f, with_m));
  INFO("MBP with the tentative m: " << weight(with_m, Viseme::MBP));
  CHECK(weight(with_m, Viseme::MBP) > 0.5f);

  // A new set that heard AA where m was: the m is gone from the preview.
  PhonemeEvent aa = s.events[2];
  aa.start = m.start;
  aa.end = open.end;
  c.clear_tentative();
  c.add_tentative(aa);
  CHECK_FALSE(c.sample(in_m + 0.001, 0.333f, 0.5f, replaced));
  CHECK(weight(replaced, Viseme::MBP) < 0.1f);
  CHECK(weight(replaced, Viseme::Ah) + weight(replaced, Viseme::Aa) > 0.3f);

  // Final events that cover the tentative ones: the frames are those of the final input alone.
  StreamingCoarticulator reference(ModelParams{}, table, 256, 256, /*preview=*/true);
  reference.push(s.events[0]);
  for (std::size_t i = 1; i < s.events.size(); ++i) {
    c.push(s.events[i]);
    reference.push(s.events[i]);
  }
  c.finish();
  reference.finish();
  for (double t = 0.35; t < s.events.back().end.seconds; t += 1.0 / 60.0) {
    Frame a, b;
    CHECK(c.sample(MediaTime{t}, 0.333f, 0.5f, a));
    CHECK(reference.sample(MediaTime{t}, 0.333f, 0.5f, b));
    for (int v = 0; v < kVisemeCount; ++v)
      CHECK(a.visemes[static_cast<std::size_t>(v)] == b.visemes[static_cast<std::size_t>(v)]);
  }
}

TEST_CASE("preview: tentative phonemes are ignored without a preview and bounded in number") {
  const auto& table = VisemeTable::defaults();
  StreamingCoarticulator plain(ModelParams{}, table, 256, 256, /*preview=*/false);
  PhonemeEvent e;
  e.phoneme = Phoneme::m;
  e.start = MediaTime{0.0};
  e.end = MediaTime{0.1};
  plain.add_tentative(e);
  CHECK(plain.tentative_count() == 0);
  StreamingCoarticulator preview(ModelParams{}, table, 256, 256, /*preview=*/true);
  for (std::size_t i = 0; i < StreamingCoarticulator::kMaxTentative + 5; ++i) {
    e.start = MediaTime{0.1 * static_cast<double>(i)};
    e.end = MediaTime{0.1 * static_cast<double>(i + 1)};
    preview.add_tentative(e);
  }
  CHECK(preview.tentative_count() == StreamingCoarticulator::kMaxTentative);
  Frame f;
  CHECK_FALSE(preview.sample(MediaTime{0.05}, 0.333f, 0.5f, f));
  CHECK(weight(f, Viseme::MBP) > 0.5f);
}
