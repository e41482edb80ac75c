#pragma once
// A program run beside the test (liblo's oscdump / oscsend, `jali dump`, `jali live`), with its
// stdout and stderr in one file, and a poll for what it should have done by now.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support/files.h"

extern char** environ;

namespace jali::test {

// A child process; killed (by its pid) when destroyed, its output file then removed.
class Child {
 public:
  // Output into a file of its own under the system's temporary directory.
  explicit Child(const std::vector<std::string>& argv) : Child(argv, unique_output_path()) {}
  // Output into `out_path`.
  Child(const std::vector<std::string>& argv, std::string out_path) : out_(std::move(out_path)) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawnp(&pid_, args[0], &fa, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() {
    terminate();
    std::remove(out_.c_str());
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0; }
  std::string output() const { return read_file(out_); }
  // Sends `sig` (e.g. SIGINT, as Ctrl-C would); wait() then collects the exit code.
  void signal(int sig) const {
    if (pid_ > 0 && !exited_) ::kill(pid_, sig);
  }
  // Waits for the child to exit on its own; returns its exit code, or -1 on timeout.
  int wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }
  void terminate() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGTERM);
      int st = 0;
      ::waitpid(pid_, &st, 0);
      exited_ = true;
    }
  }

 private:
  // A new empty file (mkstemp), so children of tests running side by side never share one.
  static std::string unique_output_path() {
    std::string path = (std::filesystem::temp_directory_path() / "jali-child-XXXXXX").string();
    const int fd = ::mkstemp(path.data());
    if (fd >= 0) ::close(fd);
    return path;
  }

  pid_t pid_ = -1;
  bool exited_ = false;
  std::string out_;
};

// Polls until pred() holds or the timeout passes.
template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

}  // namespace jali::test
