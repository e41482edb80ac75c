// One solver, two drivers: feeding the same events one by one, in blocks of 7
// and 64, or all at once gives identical articulations, constraints and sampled frames; and
// streamed frames equal the offline curves once settled.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "coarticulation/coarticulator.h"
#include "coarticulation/offline_render.h"
#include "random_speech.h"
#include "render_util.h"

using namespace jali;
using namespace jali::test;

namespace {

struct Streamed {
  std::vector<Articulation> articulations;
  std::vector<Constraint> constraints;
  std::vector<Frame> frames;
  std::vector<bool> final_when_sampled;
};

// Streams `events` in blocks of `block` (0 = all at once), sampling every frame at 60 fps as
// soon as it is settled, and the rest after finish().
Streamed stream(const std::vector<PhonemeEvent>& events, std::size_t block,
               std::size_t pulses_per_channel = 4096) {
  const auto& table = VisemeTable::defaults();
  ModelParams params;
  CoarticulationSolver solver(params, table, 1024);
  FrameSampler sampler(params, table, pulses_per_channel);
  Streamed out;
  std::array<Articulation, 5> a{};  // small on purpose: drain must be called repeatedly
  std::array<Constraint, 3> c{};
  constexpr double fps = 60.0;
  std::uint64_t k = 0;
  double settled_before = -1e300;
  const double end = events.back().end.seconds + 0.5;
  auto pump = [&] {
    for (;;) {
      const std::size_t n = solver.drain(a);
      for (std::size_t i = 0; i < n; ++i) {
        // Nothing drained reaches back before what settled_until() promised earlier.
        CHECK(a[i].start.seconds - a[i].onset >= settled_before - 1e-12);
        out.articulations.push_back(a[i]);
        sampler.add(a[i]);
      }
      const std::size_t m = solver.drain_constraints(c);
      for (std::size_t i = 0; i < m; ++i) {
        CHECK(c[i].start.seconds - c[i].ramp_in >= settled_before - 1e-12);
        out.constraints.push_back(c[i]);
        sampler.add(c[i]);
      }
      if (n < a.size() && m < c.size()) break;
    }
    const double settled = solver.settled_until().seconds;
    CHECK(settled >= settled_before);
    settled_before = settled;
    for (; static_cast<double>(k) / fps <= std::min(settled, end); ++k) {
      Frame f;
      f.index = k;
      sampler.sample(MediaTime{static_cast<double>(k) / fps}, 0.333f, 0.5f, f);
      out.frames.push_back(f);
    }
  };
  const std::size_t b = block == 0 ? events.size() : block;
  for (std::size_t i = 0; i < events.size(); i += b) {
    for (std::size_t j = i; j < std::min(events.size(), i + b); ++j)
      REQUIRE(solver.push(events[j]) == CoarticulationSolver::PushResult::Accepted);
    pump();
  }
  solver.finish();
  pump();
  CHECK(std::isinf(solver.settled_until().seconds));
  CHECK(sampler.dropped() == 0);
  CHECK(out.frames.size() >= static_cast<std::size_t>(end * fps) - 1);
  return out;
}

void require_same(const Streamed& x, const Streamed& y) {
  REQUIRE(x.articulations.size() == y.articulations.size());
  for (std::size_t i = 0; i < x.articulations.size(); ++i) REQUIRE(x.articulations[i] == y.articulations[i]);
  REQUIRE(x.constraints == y.constraints);
  const std::size_t n = std::min(x.frames.size(), y.frames.size());
  for (std::size_t i = 0; i < n; ++i) {
    REQUIRE(x.frames[i].jaw == y.frames[i].jaw);
    REQUIRE(x.frames[i].visemes == y.frames[i].visemes);
  }
}

}  // namespace

TEST_CASE("streaming: one by one, blocks of 7 and 64, or all at once give identical output") {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    const auto events = random_speech(seed, 120);
    const Streamed all = stream(events, 0);
    REQUIRE(all.articulations.size() > 100);
    require_same(stream(events, 1), all);
    require_same(stream(events, 7), all);
    require_same(stream(events, 64), all);
  }
}

TEST_CASE("streaming: settled frames equal the offline key curves (1e-6)") {
  const auto events = random_speech(11, 150);
  const Streamed s = stream(events, 1, 64);  // streaming one by one: a small sampler suffices
  const OfflineRender off = render_offline(events, ModelParams{}, VisemeTable::defaults());
  REQUIRE(off.articulations == s.articulations);
  double worst = 0.0;
  for (const Frame& f : s.frames) {
    Frame g;
    off.curves.sample(f.t, 0.333f, 0.5f, g);
    worst = std::max(worst, static_cast<double>(std::fabs(f.jaw - g.jaw)));
    for (int v = 0; v < kVisemeCount; ++v)
      worst = std::max(worst, static_cast<double>(std::fabs(f.visemes[static_cast<std::size_t>(v)] -
                                                            g.visemes[static_cast<std::size_t>(v)])));
  }
  CHECK(worst <= 1e-6);
}

TEST_CASE("streaming: StreamingCoarticulator reports frames final only once settled") {
  Seq s;
  s.word("w:0.05 1UX:0.29 t:0.18").pause(0.4);
  StreamingCoarticulator co(ModelParams{}, VisemeTable::defaults());
  Frame f;
  CHECK_FALSE(co.sample(MediaTime{0.0}, 0.333f, 0.5f, f));  // nothing known yet
  co.push(s.events[0]);
  CHECK(co.settled_until().seconds <= 0.0 - 0.15 + 1e-9);
  for (std::size_t i = 1; i < s.events.size(); ++i) co.push(s.events[i]);
  co.finish();
  CHECK(co.sample(MediaTime{0.1}, 0.333f, 0.5f, f));
  CHECK(co.sample(MediaTime{0.2}, 0.333f, 0.5f, f));
  CHECK(weight(f, Viseme::Uh) > 0.9f);
}

TEST_CASE("solver: bad events are refused and counted, never crash") {
  CoarticulationSolver solver(ModelParams{}, VisemeTable::defaults(), 32);
  PhonemeEvent e;
  e.phoneme = Phoneme::AA;
  e.start = MediaTime{1.0};
  e.end = MediaTime{1.2};
  using R = CoarticulationSolver::PushResult;
  CHECK(solver.push(e) == R::Accepted);
  PhonemeEvent before = e;
  before.start = MediaTime{0.5};
  before.end = MediaTime{0.6};
  CHECK(solver.push(before) == R::OutOfOrder);
  PhonemeEvent overlap = e;
  overlap.start = MediaTime{1.1};
  overlap.end = MediaTime{1.3};
  CHECK(solver.push(overlap) == R::Overlapping);
  PhonemeEvent bad = e;
  bad.start = MediaTime{1.3};
  bad.end = MediaTime{1.25};
  CHECK(solver.push(bad) == R::Invalid);
  bad.end = MediaTime{std::nan("")};
  CHECK(solver.push(bad) == R::Invalid);
  bad = e;
  bad.start = MediaTime{1.2};
  bad.end = MediaTime{1.3};
  bad.phoneme = static_cast<Phoneme>(200);
  CHECK(solver.push(bad) == R::Invalid);
  // A word that never ends fills the pending buffer: Full, counted.
  std::size_t full = 0;
  double t = 1.2;
  for (int i = 0; i < 100; ++i) {
    PhonemeEvent n;
    n.phoneme = Phoneme::n;  // tongue-only: waits for a lip shape further into the word
    n.start = MediaTime{t};
    n.end = MediaTime{t + 0.05};
    n.word = 7;
    t += 0.05;
    if (solver.push(n) == R::Full) ++full;
  }
  const auto& c = solver.counters();
  CHECK(c.out_of_order == 1);
  CHECK(c.overlapping == 1);
  CHECK(c.invalid == 3);
  CHECK(c.full == full);
  CHECK(full == 0);  // the search looks at most kMaxSearch ahead, so this resolves
  solver.finish();
  CHECK(solver.push(e) == R::Invalid);
  solver.reset();
  CHECK(solver.push(e) == R::Accepted);
}

TEST_CASE("solver: the output queue refuses input when nobody drains it (Full), then recovers") {
  CoarticulationSolver solver(ModelParams{}, VisemeTable::defaults(), 32);
  const auto events = random_speech(5, 400);
  std::size_t full = 0, accepted = 0;
  for (const auto& e : events) {
    const auto r = solver.push(e);
    if (r == CoarticulationSolver::PushResult::Full) ++full;
    if (r == CoarticulationSolver::PushResult::Accepted) ++accepted;
  }
  CHECK(full > 0);
  CHECK(solver.counters().full == full);
  std::array<Articulation, 16> a{};
  std::size_t drained = 0;
  while (std::size_t n = solver.drain(a)) drained += n;
  CHECK(drained > 0);
  PhonemeEvent e;
  e.phoneme = Phoneme::AA;
  e.start = events.back().end + 1.0;
  e.end = e.start + 0.1;
  CHECK(solver.push(e) == CoarticulationSolver::PushResult::Accepted);
}
