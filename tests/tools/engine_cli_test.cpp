// `jali stream` and `jali live` as a user runs them: the acceptance equivalence with
// `jali render --stats running --format csv`, several streams, and clear errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/engine_test_support.h"
#include "support/jali_command.h"
#include "support/scratch_dir.h"
#include "support/test_data.h"

using namespace jali;
using namespace jali::test;

namespace {

std::vector<std::vector<double>> read_csv(const std::string& path, std::string* header = nullptr) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::vector<double>> rows;
  if (std::getline(in, line) && header) *header = line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

double csv_max_diff(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  if (a.size() != b.size()) return 1e9;
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return 1e9;
    for (std::size_t j = 0; j < a[i].size(); ++j) m = std::max(m, std::fabs(a[i][j] - b[i][j]));
  }
  return m;
}

double horizon_ms(int rate) {
  PipelineConfig c;
  c.sample_rate = rate;
  c.latency = 0.0;
  return std::ceil(VoicePipeline(c).horizon() * 1e6) / 1e3;  // rounded up to the µs
}

}  // namespace

TEST_CASE("jali stream --latency >= horizon writes the CSV of jali render --stats running", "[engine][cli][devices_and_ports][tsan]") {
  const ScratchDir scratch("engine-cli-equivalence");
  const std::string dir = scratch.path().string();
  for (const std::string& name : corpus_names()) {
    INFO(name);
    const std::string base = corpus(name);
    const Utterance u = load_utterance(name);
    const std::string rendered = dir + "/" + name + ".render.csv";
    const std::string streamed = dir + "/" + name + ".stream.csv";
    const CommandResult r = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid --stats running --format csv -o " + rendered);
    REQUIRE(r.exit_code == 0);
    char latency[32];
    std::snprintf(latency, sizeof latency, "%.3f", horizon_ms(u.clip.sample_rate));
    const CommandResult s = run_jali("stream " + base + ".wav --phonemes " + base + ".TextGrid --latency " + latency +
                              " --aligner-lag 0 --csv " + streamed);
    INFO(s.err);
    REQUIRE(s.exit_code == 0);
    std::string h1, h2;
    const auto a = read_csv(rendered, &h1);
    const auto b = read_csv(streamed, &h2);
    CHECK(h1 == h2);
    CHECK(h1.rfind("t,ja,li,jaw,", 0) == 0);
    REQUIRE(!a.empty());
    CHECK(csv_max_diff(a, b) <= 1e-6);
    CHECK(s.err.find("deadline misses (D 2.0 ms)") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream with several pairs and --streams replicas writes one CSV per stream", "[engine][cli][devices_and_ports][tsan]") {
  const ScratchDir scratch("engine-cli-pairs");
  const std::string dir = scratch.path().string();
  const std::string a = corpus("espeak_bilabial");
  const std::string b = corpus("flite_slt_fricative");
  const CommandResult r = run_jali("stream " + a + ".wav " + b + ".wav --phonemes " + a + ".TextGrid --phonemes " + b +
                            ".TextGrid --latency 40 --workers 2 --csv " + dir + "/pair.csv");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(read_csv(dir + "/pair.s0.csv").size() == offline_frames(load_utterance("espeak_bilabial")).size());
  CHECK(read_csv(dir + "/pair.s1.csv").size() == offline_frames(load_utterance("flite_slt_fricative")).size());
  CHECK(r.err.find("stream 1:") != std::string::npos);
  const CommandResult rep = run_jali("stream " + a + ".wav --phonemes " + a + ".TextGrid --streams 3 --workers 2 --csv " +
                              dir + "/rep.csv");
  REQUIRE(rep.exit_code == 0);
  const auto r0 = read_csv(dir + "/rep.s0.csv");
  CHECK(csv_max_diff(r0, read_csv(dir + "/rep.s1.csv")) == 0.0);
  CHECK(csv_max_diff(r0, read_csv(dir + "/rep.s2.csv")) == 0.0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali stream reports bad input in one line and writes nothing", "[engine][cli][devices_and_ports][tsan]") {
  const ScratchDir scratch("engine-cli-bad-input");
  const std::string dir = scratch.path().string();
  const std::string a = corpus("espeak_bilabial");
  const std::string out = dir + "/never.csv";
  CommandResult r = run_jali("stream " + a + ".wav --phonemes " + a + ".TextGrid --phonemes " + a + ".TextGrid --csv " + out);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("one --phonemes FILE per AUDIO") != std::string::npos);
  r = run_jali("stream " + dir + "/missing.wav --phonemes " + a + ".TextGrid --csv " + out);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("missing.wav") != std::string::npos);
  // Phonemes of another, longer utterance: the files do not belong together.
  const std::string longer = corpus("festival_slt_question.TextGrid");
  r = run_jali("stream " + corpus("human_alsa_front_left.wav") + " --phonemes " + longer +
               " --csv " + out);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("do not belong together") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST_CASE("jali live without the asked-for device fails with one line naming the devices found", "[engine][cli][devices_and_ports][tsan]") {
  const CommandResult r = run_jali("live --device no-such-microphone-xyz --phonemes-from stdin");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("no-such-microphone-xyz") != std::string::npos);
  CHECK(r.err.rfind("jali live: error:", 0) == 0);
  const CommandResult bad = run_jali("live --backend coreaudio");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("portaudio") != std::string::npos);
}
