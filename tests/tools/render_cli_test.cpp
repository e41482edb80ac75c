// `jali render` through the real binary: the paper's Appendix A.1 golden example, the constraint
// audit over the dev corpus, the output formats, and the bad-input matrix at the CLI.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <regex>

#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::quoted;
using jali::test::run_jali;
namespace fs = std::filesystem;

TEST_CASE("Appendix A.1 golden: 'what' renders to exactly the walkthrough's articulations", "[render][golden]") {
  const jali::test::ScratchDir scratch("golden");
  const auto& dir = scratch.path();
  const auto wav = dir / "what.wav";
  jali::test::write_noise_wav(wav, 3.01);
  const auto out = dir / "what.json";
  const auto r = run_jali("render " + quoted(wav) + " --phonemes " + jali::test::test_data("golden/what.TextGrid") +
                          " --format json -o " + quoted(out));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(jali::test::read_file(out));
  const auto& arts = doc.at("articulations");
  // W 0.7 2.49-2.83 onset/offset 0.15; Uh 1.0 2.54-3.01 0.12; LNTD 0.7 2.83-3.01 0.12 (the first
  // Uh 2.54-2.83 articulation is merged into the extended one).
  struct Expected { const char* viseme; double power, start, end, onset, offset; };
  const Expected expected[] = {{"W", 0.7, 2.49, 2.83, 0.15, 0.15},
                               {"Uh", 1.0, 2.54, 3.01, 0.12, 0.12},
                               {"LNTD", 0.7, 2.83, 3.01, 0.12, 0.12}};
  REQUIRE(arts.size() == 3);
  for (const Expected& e : expected) {
    INFO(e.viseme);
    auto it = std::find_if(arts.begin(), arts.end(), [&](const auto& a) { return a.at("viseme") == e.viseme; });
    REQUIRE(it != arts.end());
    CHECK((*it)["power"].get<double>() == Approx(e.power).margin(1e-6));
    CHECK((*it)["start"].get<double>() == Approx(e.start).margin(1e-6));
    CHECK((*it)["end"].get<double>() == Approx(e.end).margin(1e-6));
    CHECK((*it)["onset"].get<double>() == Approx(e.onset).margin(1e-6));
    CHECK((*it)["offset"].get<double>() == Approx(e.offset).margin(1e-6));
  }
  fs::remove_all(dir);
}

TEST_CASE("constraint audit over every dev-corpus utterance: bilabials and labiodentals 100 %", "[render][audit]") {
  std::size_t held[3] = {0, 0, 0}, checked[3] = {0, 0, 0};
  std::printf("\nconstraint audit (jali render --audit), held/checked per utterance:\n");
  std::printf("%-24s %12s %12s %12s\n", "utterance", "bilabial", "labiodental", "sibilant");
  const std::regex row(R"(audit\s+constraint (\d):.*?(\d+) / (\d+))");
  for (const std::string& u : jali::test::corpus_names()) {
    const std::string base = corpus(u);
    const auto r = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid --audit");
    INFO(u << "\n" << r.err << r.out);
    REQUIRE(r.exit_code == 0);
    std::size_t h[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    int rows = 0;
    for (std::sregex_iterator it(r.out.begin(), r.out.end(), row), end; it != end; ++it) {
      const int i = std::stoi((*it)[1]) - 1;
      h[i] = std::stoul((*it)[2]);
      c[i] = std::stoul((*it)[3]);
      held[i] += h[i];
      checked[i] += c[i];
      ++rows;
    }
    REQUIRE(rows == 3);
    std::printf("%-24s %5zu/%-6zu %5zu/%-6zu %5zu/%-6zu\n", u, h[0], c[0], h[1], c[1], h[2], c[2]);
    CHECK(h[0] == c[0]);  // constraint 1: every bilabial closes the lips
    CHECK(h[1] == c[1]);  // constraint 2: every labiodental
  }
  std::printf("%-24s %5zu/%-6zu %5zu/%-6zu %5zu/%-6zu\n", "ALL", held[0], checked[0], held[1], checked[1],
              held[2], checked[2]);
  std::printf("shares: bilabial %.1f %%, labiodental %.1f %%, sibilant %.1f %%\n",
              100.0 * held[0] / std::max<std::size_t>(checked[0], 1),
              100.0 * held[1] / std::max<std::size_t>(checked[1], 1),
              100.0 * held[2] / std::max<std::size_t>(checked[2], 1));
  CHECK(checked[0] > 20);  // the corpus is rich in bilabials: the audit really looked
  CHECK(checked[1] > 0);
  CHECK(checked[2] > 10);
}

TEST_CASE("render formats: CSV rows per frame, MEL keys, JSON curves and frames", "[render][formats]") {
  const jali::test::ScratchDir scratch("formats");
  const auto& dir = scratch.path();
  const std::string base = corpus("espeak_bilabial");
  const std::string args = "render " + base + ".wav --phonemes " + base + ".TextGrid --fps 30 ";

  const auto csv = run_jali(args + "--format csv");
  REQUIRE(csv.exit_code == 0);
  const std::string header = csv.out.substr(0, csv.out.find('\n'));
  CHECK(header ==
        "t,ja,li,jaw,Ah,Aa,Eh,Ee,Ih,Schwa,Oh,U,Oo,Uh,Eu,R,W,JY,ShChZh,SZ,Th,FV,MBP,LNTD,GK");
  const auto rows = std::count(csv.out.begin(), csv.out.end(), '\n') - 1;
  CHECK(rows == static_cast<long>(std::ceil(1.849252 * 30)));  // every frame of the 1.85 s clip

  const auto mel = run_jali(args + "--format mel --mel-node face_rig --mel-prefix v_");
  REQUIRE(mel.exit_code == 0);
  CHECK(mel.out.find("currentUnit -time ntsc;") != std::string::npos);
  CHECK(mel.out.find("-attribute \"v_MBP\" \"face_rig\";") != std::string::npos);
  CHECK(mel.out.find("-attribute \"v_ja\"") != std::string::npos);

  const auto json_path = dir / "out.json";
  const auto js = run_jali(args + "--frames -o " + quoted(json_path));
  REQUIRE(js.exit_code == 0);
  const auto doc = nlohmann::json::parse(jali::test::read_file(json_path));
  CHECK(doc.at("visemes").size() == 21);
  CHECK(doc.at("frames").at("t").size() == static_cast<std::size_t>(rows));
  CHECK(doc.at("curves").at("MBP").size() >= 4);
  const double kps = doc.at("summary").at("keys_per_speech_second").get<double>();
  CHECK(kps > 0.0);
  // Sparse: far fewer keys than frames (§6.1: 20 points for "water" against 648 of mocap).
  CHECK(doc.at("summary").at("viseme_keys").get<double>() < 21.0 * rows / 4);
  fs::remove_all(dir);
}

TEST_CASE("render overrides: --ja / --li hold the field constant", "[render]") {
  const std::string base = corpus("flite_slt_fricative");
  const auto r = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid --format csv --ja 0.9 --li 0.2");
  REQUIRE(r.exit_code == 0);
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  int n = 0;
  while (std::getline(lines, line)) {
    double t, ja, li;
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &ja, &li) == 3);
    CHECK(ja == Approx(0.9).margin(1e-6));
    CHECK(li == Approx(0.2).margin(1e-6));
    ++n;
  }
  CHECK(n > 100);
}

TEST_CASE("render bad input: one clear error line naming the file, exit != 0, no output written", "[render][errors]") {
  const jali::test::ScratchDir scratch("bad");
  const auto& dir = scratch.path();
  const std::string base = corpus("espeak_bilabial");
  const auto out = dir / "out.json";
  const std::string bad = jali::test::test_data("bad/");
  const auto not_audio = dir / "not_audio.wav";
  std::ofstream(not_audio) << "this is text, not RIFF audio\n";

  struct Case { std::string args, must_name; };
  const Case cases[] = {
      {"render " + dir.string() + "/missing.wav --phonemes " + base + ".TextGrid", "missing.wav"},
      {"render " + not_audio.string() + " --phonemes " + base + ".TextGrid", "not_audio.wav"},
      {"render " + base + ".wav --phonemes " + bad + "truncated.TextGrid", "truncated.TextGrid"},
      {"render " + base + ".wav --phonemes " + bad + "unknown_label.TextGrid", "unknown_label.TextGrid"},
      {"render " + base + ".wav --phonemes " + bad + "overlapping_intervals.TextGrid", "overlapping_intervals.TextGrid"},
      {"render " + base + ".wav --phonemes " + bad + "backwards_interval.TextGrid", "backwards_interval.TextGrid"},
      {"render " + base + ".wav --phonemes " + bad + "empty_tier.TextGrid", "empty_tier.TextGrid"},
      {"render " + base + ".wav --phonemes " + bad + "size_mismatch.TextGrid", "size_mismatch.TextGrid"},
      {"render " + base + ".wav --phonemes " + bad + "bad_json.jsonl", "bad_json.jsonl"},
      {"render " + base + ".wav --phonemes " + dir.string() + "/nope.TextGrid", "nope.TextGrid"},
  };
  for (const Case& c : cases) {
    const auto r = run_jali(c.args + " -o " + quoted(out));
    INFO(c.args << "\nstderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(r.err.find(c.must_name) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one line
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(jali::test::staged_temporary_left(out));
  }
  fs::remove_all(dir);
}

TEST_CASE("render --transcript / --text: espeak-ng phonemes aligned by pocketsphinx", "[render][transcript]") {
  const std::string base = corpus("espeak_bilabial");
  const auto r = run_jali("render " + base + ".wav --transcript " + base + ".txt --audit --summary");
  INFO(r.err << r.out);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("7 words") != std::string::npos);  // "Bob bought my mom a pumpkin pie."
  CHECK(r.out.find("constraint 1: bilabials close the lips      10 / 10") != std::string::npos);

  const auto t = run_jali("render " + base + ".wav --text 'Bob bought my mom a pumpkin pie.' --format csv");
  REQUIRE(t.exit_code == 0);
  CHECK(std::count(t.out.begin(), t.out.end(), '\n') == 1 + static_cast<long>(std::ceil(1.849252 * 60)));

  const auto both = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid --text hi");
  CHECK(both.exit_code != 0);
}

TEST_CASE("render and analyze onto a full disk fail loudly, to a file as to stdout", "[render][cli]") {
  if (!std::filesystem::exists("/dev/full")) {
    WARN("SKIPPED: no /dev/full");
    return;
  }
  const std::string base = corpus("espeak_bilabial");
  const auto to_file = run_jali("render " + base + ".wav --phonemes " + base + ".TextGrid -o /dev/full");
  CHECK(to_file.exit_code == 2);
  CHECK_THAT(to_file.err, Catch::Contains("/dev/full"));
  for (const std::string& args : {"render " + base + ".wav --phonemes " + base + ".TextGrid",
                                 "analyze " + base + ".wav"}) {
    INFO(args);
    const int status = std::system((std::string(JALI_BINARY) + " " + args + " >/dev/full 2>/dev/null").c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
  }
  CHECK(std::filesystem::is_character_file("/dev/full"));
}
