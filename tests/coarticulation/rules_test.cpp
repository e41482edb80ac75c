// The co-articulation rules of paper §4.2, one test each, named after the paper's numbering,
// plus the Appendix A.1 golden walkthrough of 'what'.
#include <catch2/catch.hpp>

#include "coarticulation/constraint_audit.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "render_util.h"

using namespace jali;
using namespace jali::test;
using Approx = Catch::Detail::Approx;

namespace {
void require_articulation(const Articulation& a, Viseme v, float power, double start, double end,
                          double onset, double offset) {
  INFO("viseme " << viseme_name(a.viseme));
  CHECK(a.viseme == v);
  CHECK(a.power == Approx(power).margin(1e-6));
  CHECK(a.start.seconds == Approx(start).margin(1e-6));
  CHECK(a.end.seconds == Approx(end).margin(1e-6));
  CHECK(a.onset == Approx(onset).margin(1e-6));
  CHECK(a.offset == Approx(offset).margin(1e-6));
}

AuditReport audit(const Seq& s, const OfflineRender& r) {
  return audit_constraints(s.events, VisemeTable::defaults(), [&r](MediaTime t, Frame& f) {
    r.curves.sample(t, 0.333f, 0.5f, f);
  });
}
}  // namespace

TEST_CASE("golden: Appendix A.1 'what' (w 2.49-2.54, 1UX 2.54-2.83, t 2.83-3.01)") {
  Seq s;
  s.at(2.49).word("w:0.05 1UX:0.29 t:0.18");
  const auto r = render(s);
  REQUIRE(r.articulations.size() == 3);
  // ARTICULATE(w, 7, 2.49, 2.83, 150ms, 150ms)
  require_articulation(r.articulations[0], Viseme::W, 0.7f, 2.49, 2.83, 0.150, 0.150);
  // ARTICULATE(UX, 10, 2.54, 2.83, 120ms, 120ms), then extended by the t:
  // ARTICULATE(UX, 10, 2.54, 3.01, 120ms, 120ms) -- the first is merged into the extension
  require_articulation(r.articulations[1], Viseme::Uh, 1.0f, 2.54, 3.01, 0.120, 0.120);
  // ARTICULATE(t, 7, 2.83, 3.01, 120ms, 120ms)
  require_articulation(r.articulations[2], Viseme::LNTD, 0.7f, 2.83, 3.01, 0.120, 0.120);
  CHECK(r.articulations[0].phoneme == Phoneme::w);
  CHECK(r.articulations[1].phoneme == Phoneme::UX);
  CHECK(r.articulations[2].phoneme == Phoneme::t);
  // The t is an obstruent longer than a frame: habit 7 narrows the jaw over it.
  const auto jaw = of(r, Constraint::Kind::JawClosure);
  REQUIRE(jaw.size() == 1);
  CHECK(jaw[0].phoneme == Phoneme::t);
  // As an aligner writes it, with silence before and after: the same three articulations (the
  // pause before gives the w nothing to reach back to; the t closed the jaw, so the pause after
  // holds nothing).
  Seq q;
  q.pause(2.49).word("w:0.05 1UX:0.29 t:0.18").pause(0.5);
  const auto rq = render(q);
  REQUIRE(rq.articulations.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    Articulation a = rq.articulations[i];
    a.first_event -= 1;
    a.last_event -= 1;
    CHECK(a == r.articulations[i]);
  }
}

TEST_CASE("constraint 1: bilabials close the lips, even in a de-stressed word") {
  Seq s;
  s.word("k:0.08 1AE:0.15 t:0.08").word("AX:0.06 m:0.06", true).word("1AA:0.2 p:0.07 AX:0.1");
  const auto r = render(s);
  const auto& m = s.events[4];
  REQUIRE(m.phoneme == Phoneme::m);
  const Frame f = frame_at(r, mid(m));
  CHECK(weight(f, Viseme::MBP) >= 0.5f);  // the word's amplitude is 0.3
  for (Viseme v : {Viseme::Ah, Viseme::Aa, Viseme::Eh, Viseme::Uh}) CHECK(weight(f, v) <= weight(f, Viseme::MBP));
  const auto rep = audit(s, r);
  CHECK(rep.bilabial.checked == 2);
  CHECK(rep.bilabial.share() == 1.0);
  CHECK(of(r, Constraint::Kind::LipClosure).size() == 2);
}

TEST_CASE("constraint 2: labiodentals touch lip to teeth, even in a de-stressed word ('of')") {
  Seq s;
  s.word("AW:0.1 t:0.06").word("AX:0.05 v:0.05", true).word("w:0.07 1ER:0.2 k:0.1");
  const auto r = render(s);
  const auto& v = s.events[3];
  REQUIRE(v.phoneme == Phoneme::v);
  const Frame f = frame_at(r, mid(v));
  CHECK(weight(f, Viseme::FV) >= 0.5f);
  CHECK(weight(f, Viseme::Ah) <= weight(f, Viseme::FV));
  const auto rep = audit(s, r);
  CHECK(rep.labiodental.checked == 1);
  CHECK(rep.labiodental.share() == 1.0);
}

TEST_CASE("constraint 3: sibilants narrow the jaw greatly ('chess', 'sass')") {
  Seq s;
  s.word("C:0.1 1EH:0.2 s:0.15").pause(0.2).word("s:0.12 1AE:0.25 s:0.15");
  const auto r = render(s);
  const auto rep = audit(s, r);
  CHECK(rep.sibilant.checked == 4);
  CHECK(rep.sibilant.share() == 1.0);
  // Every sibilant gets a jaw closure, even one shorter than a frame.
  Seq short_s;
  short_s.word("1AA:0.2 s:0.02 AX:0.2");
  const auto r2 = render(short_s);
  REQUIRE(of(r2, Constraint::Kind::JawClosure).size() == 1);
  CHECK(frame_at(r2, mid(short_s.events[1])).jaw <= 0.5f * frame_at(r2, mid(short_s.events[0])).jaw);
}

TEST_CASE("constraint 4: non-nasals never borrow closed lips, nasals may ('bumped' vs 'hymn')") {
  Seq s;
  s.word("b:0.06 1UX:0.15 m:0.07 p:0.06 t:0.08");  // the final t looks back past p and m
  const auto r = render(s);
  const auto uh = of(r, Viseme::Uh);
  REQUIRE(uh.size() == 2);
  CHECK(uh[1].first_event == 4);  // the t shows the open UX, not the closed MBP
  CHECK(uh[1].power == uh[0].power);
  for (const auto& a : of(r, Viseme::MBP)) CHECK(a.last_event <= 3);

  Seq h;
  h.word("h:0.05 1IH:0.15 m:0.1 n:0.08");  // the final nasal n may keep the lips closed
  const auto r2 = render(h);
  const auto mbp = of(r2, Viseme::MBP);
  REQUIRE(mbp.size() == 1);
  CHECK(mbp[0].last_event == 3);
}

TEST_CASE("convention 1: lexically stressed vowels are strongly articulated ('water')") {
  Seq s;
  s.word("w:0.08 1AO:0.2 t:0.06 0ER:0.15");
  const auto r = render(s);
  CHECK(of(r, Viseme::Ah).at(0).power == Approx(1.0));
  CHECK(of(r, Viseme::Eu).at(0).power == Approx(0.7));
  // Secondary stress is normal by default, high when configured.
  Seq s2;
  s2.word("2AE:0.2 k:0.1");
  CHECK(of(render(s2), Viseme::Aa).at(0).power == Approx(0.7));
  ModelParams p;
  p.secondary_stress_is_high = true;
  CHECK(of(render(s2, p), Viseme::Aa).at(0).power == Approx(1.0));
}

TEST_CASE("convention 2: de-stressed words are weakly articulated ('cats and dogs')") {
  Seq s;
  s.word("k:0.07 1AE:0.15 t:0.06 s:0.1").word("1AE:0.08 n:0.05 d:0.04", true).word("d:0.06 1AO:0.2 g:0.06 z:0.1");
  const auto r = render(s);
  for (const auto& a : r.articulations) {
    if (a.first_event >= 4 && a.last_event <= 6 && a.phoneme != Phoneme::AE)
      CHECK(a.power == Approx(0.3));
  }
  // A stressed vowel inside a de-stressed word is normal, not high (§4.2 "Amplitude").
  const auto aa = of(r, Viseme::Aa);
  REQUIRE(aa.size() == 2);
  CHECK(aa[0].power == Approx(1.0));
  CHECK(aa[1].power == Approx(0.7));
}

TEST_CASE("convention 3: pauses leave the mouth open (the open shape is held, closed lips are not)") {
  Seq s;
  s.word("h:0.05 1AA:0.2").pause(0.6).word("1AA:0.2 m:0.15").pause(0.6);
  const auto r = render(s);
  const auto ah = of(r, Viseme::Ah);
  REQUIRE(ah.size() == 2);
  CHECK(ah[0].end.seconds == Approx(0.25 + 0.25));  // held for pause_hold into the pause
  CHECK(ah[0].last_event == 1);  // a pause longer than the hold ends the run: no merge across
  // A pause short enough to be held whole counts as the previous phoneme: duplicates merge.
  Seq q;
  q.word("1AA:0.2").pause(0.1).word("1AA:0.2");
  const auto rq = render(q);
  REQUIRE(of(rq, Viseme::Ah).size() == 1);
  CHECK(of(rq, Viseme::Ah)[0].end == q.events[2].end);
  const auto mbp = of(r, Viseme::MBP);
  REQUIRE(mbp.size() == 1);
  CHECK(mbp[0].end == s.events[4].end);  // not held
  // Into the pause the vowel still shows (jaw open) after its sound ended ...
  const Frame f = frame_at(r, 0.25 + 0.1);
  CHECK(weight(f, Viseme::Ah) > 0.5f);
  CHECK(f.jaw > 0.1f);
  // ... where without the hold it would already be closing.
  // After a phoneme that closed the jaw the mouth was not open: nothing is held, the jaw does
  // not re-open in the silence.
  Seq n;
  n.word("1AE:0.2 n:0.1").pause(0.5);
  const auto rn = render(n);
  CHECK(of(rn, Viseme::Aa).at(0).end == n.events[1].end);
  CHECK(frame_at(rn, 0.3 + 0.1).jaw <= frame_at(rn, mid(n.events[1])).jaw + 1e-6f);
  ModelParams no_hold;
  no_hold.pause_hold = 0.0;
  const auto r0 = render(s, no_hold);
  CHECK(of(r0, Viseme::Ah).at(0).end.seconds == Approx(0.25));
  CHECK(weight(frame_at(r0, 0.35), Viseme::Ah) < 0.5f * weight(f, Viseme::Ah));
}

TEST_CASE("habit 1: duplicated visemes merge — 'pop man' is one MBP arc") {
  Seq s;
  s.word("p:0.08 1AA:0.2 p:0.08").word("m:0.08 1AE:0.2 n:0.1");
  const auto r = render(s);
  const auto mbp = of(r, Viseme::MBP);
  REQUIRE(mbp.size() == 2);
  CHECK(mbp[0].first_event == 0);
  CHECK(mbp[0].last_event == 0);
  CHECK(mbp[1].first_event == 2);  // the second p ...
  CHECK(mbp[1].last_event == 3);   // ... and the m: one long MMM
  CHECK(mbp[1].start == s.events[2].start);
  CHECK(mbp[1].end == s.events[3].end);
}

TEST_CASE("habit 2: lip-heavy visemes start early and end late") {
  Seq s;
  s.word("1AA:0.2 w:0.08 AX:0.15");
  const auto r = render(s);
  const auto w = of(r, Viseme::W);
  REQUIRE(w.size() == 1);
  CHECK(w[0].start == s.events[0].start);  // the previous phoneme's start
  CHECK(w[0].end == s.events[2].end);      // the next phoneme's end
  CHECK(w[0].onset == Approx(0.150));
  CHECK(w[0].offset == Approx(0.150));
}

TEST_CASE("habit 3: lip-heavy visemes replace the lip shape of non-labial neighbours ('soup')") {
  Seq s;
  s.word("s:0.12 1UW:0.2 p:0.1");
  const auto r = render(s);
  CHECK(of(r, Viseme::SZ).empty());  // the s shows the u's rounding ...
  const auto u = of(r, Viseme::U);
  REQUIRE(u.size() == 1);
  CHECK(u[0].start == s.events[0].start);
  REQUIRE(of(r, Constraint::Kind::JawClosure).size() >= 1);  // ... and still narrows the jaw
  CHECK(of(r, Constraint::Kind::JawClosure)[0].phoneme == Phoneme::s);
  CHECK(of(r, Viseme::MBP).size() == 1);  // a bilabial neighbour keeps its own (habit 4)
}

TEST_CASE("habit 4: lip-heavy visemes co-articulate with labial neighbours ('move')") {
  Seq s;
  s.word("m:0.08 1UW:0.2 v:0.08");
  const auto r = render(s);
  CHECK(of(r, Viseme::MBP).size() == 1);
  CHECK(of(r, Viseme::FV).size() == 1);
  const auto u = of(r, Viseme::U);
  REQUIRE(u.size() == 1);
  CHECK(u[0].start == s.events[0].start);
  CHECK(u[0].end == s.events[2].end);
  const Frame f = frame_at(r, mid(s.events[0]));
  CHECK(weight(f, Viseme::MBP) >= 0.5f);
  CHECK(weight(f, Viseme::U) > 0.0f);  // the rounding shows at the same time
  CHECK(audit(s, r).bilabial.share() == 1.0);
}

TEST_CASE("habit 5: tongue-only visemes have no influence on the lips ('Ann')") {
  Seq s;
  s.word("1AE:0.2 n:0.12");
  const auto r = render(s);
  const auto aa = of(r, Viseme::Aa);
  REQUIRE(aa.size() == 1);
  CHECK(aa[0].end == s.events[1].end);  // the lips keep the AE shape through the n
  REQUIRE(of(r, Viseme::LNTD).size() == 1);
  CHECK(VisemeTable::defaults().parts(Viseme::LNTD).lip == 0.0f);
  CHECK(VisemeTable::defaults().parts(Viseme::GK).lip == 0.0f);
}

TEST_CASE("habit 6: short obstruents and nasals without similar neighbours leave the jaw alone") {
  Seq s;
  s.word("1AA:0.2 t:0.02 AX:0.2");  // 20 ms < one frame (1/30 s)
  const auto r = render(s);
  CHECK(of(r, Constraint::Kind::JawClosure).empty());
  for (const auto& a : of(r, Viseme::LNTD)) CHECK_FALSE(a.jaw);
  // A similar neighbour makes even a short one count (habit 6's "with no similar neighbours").
  Seq c;
  c.word("1AA:0.2 k:0.02 t:0.02 AX:0.2");
  CHECK(of(render(c), Constraint::Kind::JawClosure).size() == 2);
}

TEST_CASE("habit 7: obstruents and nasals longer than a frame narrow the jaw") {
  Seq s;
  s.word("1AA:0.2 t:0.08 AX:0.2");
  const auto r = render(s);
  const auto jaw = of(r, Constraint::Kind::JawClosure);
  REQUIRE(jaw.size() == 1);
  CHECK(jaw[0].level == VisemeTable::defaults().parts(Viseme::LNTD).jaw);
  const float open = frame_at(r, mid(s.events[0])).jaw;
  const float at_t = frame_at(r, mid(s.events[1])).jaw;
  CHECK(at_t == Approx(0.333f * 0.25f).margin(1e-6));
  CHECK(at_t < open);
}

TEST_CASE("habit 8: 'duke' takes its lip shape from the u") {
  Seq s;
  s.word("d:0.07 1UW:0.2 k:0.09");
  const auto r = render(s);
  const auto u = of(r, Viseme::U);
  REQUIRE(u.size() == 1);
  CHECK(u[0].first_event == 0);  // d anticipates the u
  CHECK(u[0].last_event == 2);   // the last phoneme, k, looks back to the u
  CHECK(u[0].start == s.events[0].start);
  CHECK(u[0].end == s.events[2].end);
  // Across a word boundary the last phoneme still looks back, never forward.
  Seq t;
  t.word("1AA:0.2 d:0.08").word("1EH:0.2");
  const auto r2 = render(t);
  CHECK(of(r2, Viseme::Ah).at(0).last_event == 1);
  CHECK(of(r2, Viseme::Eh).at(0).first_event == 2);
}

TEST_CASE("habit 9: a viseme no rule affects is articulated as is") {
  Seq s;
  s.pause(0.3).word("1EH:0.2").pause(0.3);
  const auto r = render(s);
  REQUIRE(r.articulations.size() == 1);
  const auto& a = r.articulations[0];
  CHECK(a.viseme == Viseme::Eh);
  CHECK(a.start == s.events[1].start);
  CHECK(a.end.seconds == Approx(s.events[1].end.seconds + 0.25));  // convention 3's hold only
  CHECK(a.onset == Approx(0.12));
  CHECK(a.offset == Approx(0.12));
  ModelParams p;
  p.pause_hold = 0;
  CHECK(render(s, p).articulations.at(0).end == s.events[1].end);
}

TEST_CASE("context onsets: m p b f after a pause and after a vowel (Chandrasekaran et al. 2009)") {
  Seq s;
  s.pause(0.3).word("m:0.1 1AA:0.2 f:0.1 AX:0.1 b:0.1");
  const auto r = render(s);
  const auto mbp = of(r, Viseme::MBP);
  REQUIRE(mbp.size() == 2);
  const auto& onsets = OnsetTable::defaults();
  CHECK(mbp[0].onset == onsets.after_pause[static_cast<std::size_t>(Phoneme::m)]);
  CHECK(mbp[1].onset == onsets.after_vowel[static_cast<std::size_t>(Phoneme::b)]);
  CHECK(of(r, Viseme::FV).at(0).onset == onsets.after_vowel[static_cast<std::size_t>(Phoneme::f)]);
  for (Phoneme p : {Phoneme::m, Phoneme::p, Phoneme::b, Phoneme::f}) {
    const double a = onsets.after_pause[static_cast<std::size_t>(p)];
    const double v = onsets.after_vowel[static_cast<std::size_t>(p)];
    CHECK(a >= 0.137 - 1e-9);
    CHECK(a <= 0.240 + 1e-9);
    CHECK(v >= 0.127 - 1e-9);
    CHECK(v <= 0.188 + 1e-9);
  }
}

TEST_CASE("h takes its neighbours' lip shape and has none of its own") {
  Seq s;
  s.word("h:0.08 1AE:0.2 t:0.08");
  const auto r = render(s);
  const auto aa = of(r, Viseme::Aa);
  REQUIRE(aa.size() == 1);
  CHECK(aa[0].start == s.events[0].start);
  for (const auto& a : r.articulations) CHECK(a.phoneme != Phoneme::h);
}
