// bench::phase_streams: many streams as independent voices over one bundled utterance.
#include <catch2/catch.hpp>

#include <string>

#include "tools/bench/bench_material.h"

namespace {
jali::bench::BenchMaterial material(double seconds) {
  const std::string dir = jali::bench::corpus_dir();
  return jali::bench::load_material(dir + "/human_alsa_front_left.wav", dir + "/human_alsa_front_left.TextGrid", 48000,
                                    seconds);
}
}  // namespace

TEST_CASE("bench material: stream i plays the tiling from i/N of an utterance in, its phonemes in its own time") {
  const auto m = material(5.0);
  REQUIRE(m.utterance_samples > 0);
  REQUIRE(m.clip.samples.size() == 5 * 48000);
  const int n = 8;
  const auto phased = jali::bench::phase_streams(m, n);
  REQUIRE(phased.offsets.size() == n);
  REQUIRE(phased.phonemes.size() == n);

  // Stream 0 is the material itself.
  CHECK(phased.offsets[0] == 0);
  CHECK(phased.stream_samples(m, 0).data() == m.clip.samples.data());
  CHECK(phased.stream_samples(m, 0).size() == m.clip.samples.size());
  REQUIRE(phased.phonemes[0].size() == m.speech.phonemes.size());

  for (int i = 1; i < n; ++i) {
    const std::size_t off = phased.offsets[i];
    INFO("stream " << i << ", offset " << off);
    // Evenly spread over one utterance, in order, so the streams also end one after another.
    CHECK(off > phased.offsets[i - 1]);
    CHECK(off < m.utterance_samples);
    CHECK(off == m.utterance_samples * i / n);
    const auto samples = phased.stream_samples(m, i);
    CHECK(samples.size() == m.clip.samples.size() - off);
    CHECK(samples[0] == m.clip.samples[off]);
    // Every phoneme that starts at or after the offset, shifted into the stream's own time;
    // the one the start cuts into is left out.
    const double shift = static_cast<double>(off) / 48000.0;
    std::size_t expected = 0;
    for (const auto& p : m.speech.phonemes) expected += p.start.seconds >= shift ? 1 : 0;
    const auto& mine = phased.phonemes[i];
    REQUIRE(mine.size() == expected);
    REQUIRE(!mine.empty());
    CHECK(mine.front().start.seconds >= 0.0);
    const std::size_t skipped = m.speech.phonemes.size() - expected;
    for (std::size_t k = 0; k < mine.size(); ++k) {
      const auto& src = m.speech.phonemes[k + skipped];
      CHECK(mine[k].phoneme == src.phoneme);
      CHECK(mine[k].start.seconds == src.start.seconds - shift);
      CHECK(mine[k].end.seconds == src.end.seconds - shift);
      CHECK(mine[k].end.seconds <= static_cast<double>(samples.size()) / 48000.0 + 1e-9);
    }
  }
}

TEST_CASE("bench material: phasing needs a whole tiling") {
  auto m = material(2.0);
  m.utterance_samples = 0;
  CHECK_THROWS(jali::bench::phase_streams(m, 4));
}
