// The model on the development corpus (tests/data/corpus: real and synthetic speech with
// TextGrids as Montreal Forced Aligner writes them): every label is known, every constraint
// holds, and streaming equals offline. The TextGrid reading here is a minimal test-only reader
// (the product's reader lives in runtime/sources/).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "coarticulation/coarticulator.h"
#include "coarticulation/constraint_audit.h"
#include "coarticulation/function_words.h"
#include "coarticulation/notation.h"
#include "coarticulation/offline_render.h"
#include "support/test_data.h"

using namespace jali;

namespace {

struct Interval {
  double start, end;
  std::string text;
};

std::vector<Interval> read_tier(const std::string& path, const std::string& tier) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::vector<Interval> out;
  std::string line, name;
  Interval cur{};
  auto value = [](const std::string& l) { return l.substr(l.find('=') + 1); };
  while (std::getline(in, line)) {
    if (line.find("name =") != std::string::npos) {
      name = value(line);
      name = name.substr(name.find('"') + 1);
      name = name.substr(0, name.find('"'));
    } else if (name == tier && line.find("intervals [") != std::string::npos) {
      cur = Interval{};
    } else if (name == tier && line.find("xmin =") != std::string::npos) {
      cur.start = std::stod(value(line));
    } else if (name == tier && line.find("xmax =") != std::string::npos) {
      cur.end = std::stod(value(line));
    } else if (name == tier && line.find("text =") != std::string::npos) {
      std::string t = value(line);
      t = t.substr(t.find('"') + 1);
      cur.text = t.substr(0, t.rfind('"'));
      out.push_back(cur);
    }
  }
  return out;
}

std::vector<PhonemeEvent> events_of(const std::string& name) {
  const std::string path = jali::test::corpus(name + ".TextGrid");
  const auto words = read_tier(path, "words");
  const auto phones = read_tier(path, "phones");
  REQUIRE(!phones.empty());
  std::vector<PhonemeEvent> ev;
  for (const auto& ph : phones) {
    INFO(name << ": phone '" << ph.text << "' at " << ph.start);
    const auto sp = from_arpabet(ph.text);
    REQUIRE(sp.has_value());
    REQUIRE(sp->count == 1);
    PhonemeEvent e;
    e.phoneme = sp->items[0].phoneme;
    e.stress = sp->items[0].stress;
    e.start = MediaTime{ph.start};
    e.end = MediaTime{ph.end};
    if (e.phoneme != Phoneme::Silence) {
      for (std::size_t w = 0; w < words.size(); ++w) {
        if (ph.start >= words[w].start - 1e-9 && ph.end <= words[w].end + 1e-9) {
          e.word = static_cast<std::uint32_t>(w);
          e.word_first = ph.start <= words[w].start + 1e-9;
          e.word_last = ph.end >= words[w].end - 1e-9;
          e.destressed_word = is_function_word(words[w].text);
        }
      }
    }
    ev.push_back(e);
  }
  return ev;
}

const char* const kCorpus[] = {"espeak_bilabial",       "espeak_loud_emphatic",
                               "festival_kal_bilabial", "festival_slt_question",
                               "flite_slt_fricative",   "human_alsa_front_left",
                               "human_librivox_0880"};

}  // namespace

TEST_CASE("corpus: every constraint holds on the development corpus, streaming equals offline") {
  const auto& table = VisemeTable::defaults();
  const ModelParams params;
  for (const char* name : kCorpus) {
    INFO(name);
    const auto ev = events_of(name);
    const auto off = render_offline(ev, params, table);
    CHECK(off.counters.accepted == ev.size());
    const auto rep = audit_constraints(ev, table, [&off](MediaTime t, Frame& f) {
      off.curves.sample(t, 0.333f, 0.5f, f);
    });
    CHECK(rep.failures.empty());
    CHECK(rep.bilabial.share() == 1.0);
    CHECK(rep.labiodental.share() == 1.0);
    CHECK(rep.sibilant.share() == 1.0);

    StreamingCoarticulator co(params, table);
    double worst = 0.0;
    std::size_t k = 0;
    auto drain_frames = [&] {
      for (; static_cast<double>(k) / 60.0 <= std::min(co.settled_until().seconds, ev.back().end.seconds); ++k) {
        const MediaTime t{static_cast<double>(k) / 60.0};
        Frame f, g;
        REQUIRE(co.sample(t, 0.333f, 0.5f, f));
        off.curves.sample(t, 0.333f, 0.5f, g);
        worst = std::max(worst, static_cast<double>(std::fabs(f.jaw - g.jaw)));
        for (int v = 0; v < kVisemeCount; ++v)
          worst = std::max(worst, static_cast<double>(std::fabs(f.visemes[static_cast<std::size_t>(v)] -
                                                                g.visemes[static_cast<std::size_t>(v)])));
      }
    };
    for (const auto& e : ev) {
      co.push(e);
      drain_frames();
    }
    co.finish();
    drain_frames();
    CHECK(worst <= 1e-6);
    CHECK(co.sampler().dropped() == 0);
    // Sparse: a handful of keys per phoneme (paper §6.1).
    CHECK(off.curves.viseme_key_count() <= 6 * ev.size());
  }
}
