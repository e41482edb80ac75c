// `jali render` shows a progress line on stderr while it works, redrawn in place with '\r', when
// stderr is a terminal (here a pseudo-terminal, with a 3-minute --transcript render: the dev
// corpus said eleven times over), and writes none to a pipe.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sndfile.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "support/corpus_utterance.h"
#include "analysis/resampler.h"
#include "tools/cli_support.h"

using jali::test::corpus;
namespace fs = std::filesystem;

namespace {

// The corpus at 16 kHz, `rounds` times in a row, and its transcript.
void write_long_take(const fs::path& wav, const fs::path& txt, int rounds) {
  std::vector<float> all;
  std::string text;
  for (int r = 0; r < rounds; ++r)
    for (const std::string& u : jali::test::corpus_names()) {
      const jali::AudioClip clip = jali::test::corpus_clip(u);
      jali::StreamingResampler resampler(clip.sample_rate, 16000);
      resampler.process(clip.samples, all);
      resampler.finish(all);
      text += jali::test::read_file(corpus(u) + ".txt") + "\n";
    }
  SF_INFO info{};
  info.samplerate = 16000;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(wav.c_str(), SFM_WRITE, &info);
  REQUIRE(f != nullptr);
  sf_write_float(f, all.data(), static_cast<sf_count_t>(all.size()));
  sf_close(f);
  std::ofstream(txt) << text;
}

struct PtyRun {
  int exit_code = -1;
  std::string output;  // everything the terminal received (stdout and stderr)
};

// Runs `jali args...` with stdin, stdout and stderr on a fresh pseudo-terminal.
PtyRun run_on_pty(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::vector<std::string> owned = {JALI_BINARY};
  owned.insert(owned.end(), args.begin(), args.end());
  for (auto& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  PtyRun run;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) {
      run.output.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;  // EIO once the child has closed the terminal
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace

TEST_CASE("render progress: a line redrawn in place on a terminal, nothing on a pipe", "[render][progress]") {
  const jali::test::ScratchDir scratch("progress");
  const auto& dir = scratch.path();
  const auto wav = dir / "long.wav", txt = dir / "long.txt", out = dir / "long.json";
  write_long_take(wav, txt, 11);
  SF_INFO info{};
  SNDFILE* f = sf_open(wav.c_str(), SFM_READ, &info);
  REQUIRE(f != nullptr);
  sf_close(f);
  REQUIRE(static_cast<double>(info.frames) / info.samplerate > 180.0);  // a 3-minute take

  const PtyRun tty = run_on_pty({"render", wav.string(), "--transcript", txt.string(), "-o", out.string()});
  INFO(tty.output);
  REQUIRE(tty.exit_code == 0);
  CHECK(fs::file_size(out) > 0);
  // The line: the stages, each drawn over the previous with a carriage return ...
  CHECK(tty.output.find("\rjali render: aligning") != std::string::npos);
  CHECK(tty.output.find("\rjali render: rendering") != std::string::npos);
  // ... the elapsed time ticking while the alignment (one long search) runs ...
  CHECK(tty.output.find("jali render: aligning  0:01") != std::string::npos);
  // ... and erased at the end: the last thing written is a carriage return after blanks.
  REQUIRE_FALSE(tty.output.empty());
  CHECK(tty.output.back() == '\r');
  CHECK(tty.output.find('\n') == std::string::npos);  // no warning, nothing scrolled

  // A pipe (here: stderr into `cat`) gets none of it.
  const auto err = dir / "err.txt";
  const std::string cmd = std::string(JALI_BINARY) + " render " + corpus("espeak_bilabial") +
                          ".wav --transcript " + corpus("espeak_bilabial") + ".txt -o " +
                          (dir / "short.json").string() + " 2>&1 >/dev/null | cat > " + err.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string piped = jali::test::read_file(err);
  CHECK(piped.empty());
}
