#pragma once
// Runs the built `jali` binary (JALI_BINARY: only the tools suite has it) as a user would, from
// a shell, and captures what it printed and its exit code.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/files.h"

namespace jali::test {

struct CommandResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out;     // stdout (and stderr, with Stderr::WithStdout)
  std::string err;     // stderr
};

enum class Stderr { Apart, WithStdout };

// Runs `jali <args>` (args quoted as a shell needs them; a redirection of stdin in them wins over
// the default /dev/null) and captures stdout and stderr, in files of its own.
inline CommandResult run_jali(const std::string& args, Stderr stderr_to = Stderr::Apart) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const auto out = dir / ("jali-cli-" + tag + ".out");
  const auto err = dir / ("jali-cli-" + tag + ".err");
  const std::string streams = stderr_to == Stderr::WithStdout ? " >" + out.string() + " 2>&1"
                                                               : " >" + out.string() + " 2>" + err.string();
  const std::string cmd = std::string(JALI_BINARY) + " </dev/null " + args + streams;
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// A path in single quotes, for a command line (paths with spaces).
inline std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// What a shell command prints on stdout (popen); empty when it cannot run.
inline std::string shell_output(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
    ::pclose(p);
  }
  return out;
}

}  // namespace jali::test
