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
