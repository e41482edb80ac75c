// The README's main command (tools/scripts/quickstart.sh) streams the bundled sample in real
// time with the live meter: `jali stream SAMPLE --phonemes TEXTGRID --realtime --latency 250
// --meter`. This runs that line as the script does, in a pipe (plain meter lines) and under a
// pseudo-terminal (`script`, the in-place redraw a user sees), and checks it ends by itself
// with a meter that moved: the bilabial sample must show its MBP closures.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <regex>
#include <string>

#include "tools/cli_support.h"

using namespace jali::test;

namespace {

const std::string kSample = "espeak_bilabial";

std::string quickstart_args() {
  return "stream " + corpus(kSample + ".wav") + " --phonemes " + corpus(kSample + ".TextGrid") +
         " --realtime --latency 250 --meter";
}

}  // namespace

TEST_CASE("quick start: the sample streams in real time with a meter and ends by itself", "[quickstart]") {
  // The script's line must still be the one tested here.
  const std::string script = read_file(jali::test::source_file("tools/scripts/quickstart.sh"));
  REQUIRE(script.find("--realtime --latency 250 --meter") != std::string::npos);
  REQUIRE(script.find("sample=tests/data/corpus/" + kSample) != std::string::npos);

  const auto t0 = std::chrono::steady_clock::now();
  const CommandResult r = run_jali(quickstart_args());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // Paced at real time: it cannot end before the 1.85 s of audio have played.
  CHECK(wall >= 1.8);

  // Not a terminal: one plain meter line per 0.5 s of media time, then the summary.
  std::size_t lines = 0;
  for (std::size_t p = r.err.find("meter: t="); p != std::string::npos; p = r.err.find("meter: t=", p + 1)) ++lines;
  CHECK(lines == 4);
  std::smatch m;
  const std::regex summary(R"(meter: stream 0, 111 frames to t=1\.833 s; peak JA ([0-9.]+), LI ([0-9.]+); widest visemes (.*))");
  REQUIRE(std::regex_search(r.err, m, summary));
  CHECK(std::stod(m[1]) > 0.2);
  CHECK(std::stod(m[2]) > 0.2);
  // "Bob ... my mom ... pumpkin pie": the lip closures show on the meter lines.
  double mbp_peak = 0.0;
  const std::regex mbp(R"(meter: t=[^\n]*\| [^\n]*MBP ([0-9.]+))");
  for (auto it = std::sregex_iterator(r.err.begin(), r.err.end(), mbp); it != std::sregex_iterator(); ++it)
    mbp_peak = std::max(mbp_peak, std::stod((*it)[1]));
  CHECK(mbp_peak >= 0.5);
  // The engine's counters are printed at the end (their values depend on the machine's load:
  // deadline misses are a benchmark figure, not a test assertion).
  CHECK(r.err.find("jali stream: exit: stream 0: 111 frames") != std::string::npos);
  CHECK(r.err.find("dropped: audio 0 blocks (0 samples), phonemes 0, frames 0") != std::string::npos);
}

TEST_CASE("quick start on a terminal: the meter redraws in place", "[quickstart]") {
  if (std::system("command -v script >/dev/null 2>&1") != 0) {
    WARN("SKIPPED: util-linux `script` not installed (no pseudo-terminal to test with)");
    SUCCEED();
    return;
  }
  const jali::test::ScratchDir scratch("quickstart-tty");
  const auto& dir = scratch.path();
  const auto log = dir / "tty.log";
  // `script` gives the command a pseudo-terminal, so the meter sees isatty() and redraws.
  const std::string cmd = "script -qec '" + std::string(JALI_BINARY) + " " + quickstart_args() + "' " +
                          log.string() + " >/dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string text = read_file(log);
  CHECK(text.find("\x1b[2A\r") != std::string::npos);  // cursor up over the two meter lines
  CHECK(text.find("frame    110") != std::string::npos);
  CHECK(text.find("meter: stream 0, 111 frames") != std::string::npos);
  CHECK(text.find("meter: t=") == std::string::npos);  // no plain lines on a terminal
}
