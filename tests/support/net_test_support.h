#pragma once
// Helpers for the net tests: generated frames, free loopback ports, and third-party programs
// (liblo's oscdump / oscsend, our jali CLI) run as child processes with their output in a file.
#include <signal.h>
#include <spawn.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "coarticulation/vocabulary/frame.h"
#include "net/osc_listener.h"
#include "net/udp_socket.h"

extern char** environ;

namespace jali::net::test {

// Frame k of a generated stream: every field differs from frame to frame and stays in 0..1.
inline Frame make_frame(std::uint64_t k, std::uint32_t stream = 0, double fps = 60.0) {
  Frame f;
  f.index = k;
  f.stream = stream;
  f.t = MediaTime{static_cast<double>(k) / fps};
  f.ja = static_cast<float>(0.5 + 0.4 * std::sin(0.37 * static_cast<double>(k)));
  f.li = static_cast<float>(0.5 + 0.4 * std::cos(0.23 * static_cast<double>(k)));
  f.jaw = static_cast<float>(0.3 + 0.25 * std::sin(0.11 * static_cast<double>(k) + 1.0));
  for (int v = 0; v < kVisemeCount; ++v)
    f.visemes[static_cast<std::size_t>(v)] =
        static_cast<float>(0.5 + 0.45 * std::sin(0.05 * static_cast<double>(k) + 0.7 * v));
  return f;
}

// A UDP port on 127.0.0.1 that was free a moment ago.
inline std::uint16_t free_port() {
  UdpSocket s = UdpSocket::bound(ListenerConfig::loopback(0).local);
  return s.local_endpoint().port();
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

inline std::string temp_path(const std::string& name) {
  return "/tmp/jali_net_test_" + std::to_string(::getpid()) + "_" + name;
}

// A child process with stdout and stderr in a file; killed (by its pid) when destroyed.
class Child {
 public:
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
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGTERM);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
    std::remove(out_.c_str());
  }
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

}  // namespace jali::net::test
