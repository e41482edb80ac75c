// `jali live` until Ctrl-C, as a VTuber runs it (JACK dummy server as the capture device,
// --phonemes-from none, frames to a receiver in the test over OSC): SIGINT ends it with exit
// code 130 (as `jali stream`), its CSV committed; on the way, /jali/announce states its --fps and
// --latency, and every frame reaches the receiver at least L after its time tag (the tag is when
// its sound was captured: docs/protocol.md, "Time tags").
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "tools/cli_support.h"
#include "tools/osc_receiver.h"

extern char** environ;

using namespace std::chrono_literals;

namespace {

bool jack_running() { return std::system("jack_lsp >/dev/null 2>&1") == 0; }

// `jali live ...` as a child with stderr in a file; killed by its pid if the test gives up.
class LiveProcess {
 public:
  LiveProcess(const std::vector<std::string>& args, const std::string& err_path) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> argv{JALI_BINARY, "live"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> p;
    for (auto& a : argv) p.push_back(a.data());
    p.push_back(nullptr);
    if (posix_spawn(&pid_, JALI_BINARY, &fa, nullptr, p.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~LiveProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  void signal(int sig) const { ::kill(pid_, sig); }
  // The exit code, or -1 when it did not exit normally within the timeout.
  int wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        reaped_ = true;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

}  // namespace

TEST_CASE("jali live: Ctrl-C ends it with exit code 130, announce and time tags as configured",
          "[live][osc][sigint][devices_and_ports]") {
  if (!jack_running()) {
    WARN("SKIPPED: no JACK server running (source tools/scripts/jack-dummy.sh; start_jack_dummy)");
    SUCCEED("skipped: no JACK server");
    return;
  }
  const auto dir = jali::test::temp_dir("live-sigint");
  const auto csv = dir / "live.csv", err = dir / "live.err";
  jali::test::OscReceiver receiver;
  const double latency_ms = 60.0;
  LiveProcess live({"--device", "system", "--client-name", "jali-sigint-" + std::to_string(::getpid()),
                    "--phonemes-from", "none", "--fps", "30", "--latency", "60", "--osc", receiver.endpoint(),
                    "--csv", csv.string()},
                   err.string());
  REQUIRE(live.started());
  // Frames flow: 30 of them is a second of capture.
  const bool flowing = receiver.wait_for("/jali/frame", 30, 20000ms);
  INFO(jali::test::slurp(err));
  REQUIRE(flowing);
  const auto before = receiver.messages();  // all released by audio up to t_k + L
  live.signal(SIGINT);
  const int code = live.wait(10000ms);
  const std::string log = jali::test::slurp(err);
  INFO(log);
  CHECK(code == 130);
  CHECK(log.find("jali live: exit: stream 0:") != std::string::npos);
  // The CSV is committed, nothing left staged beside it.
  CHECK(std::filesystem::exists(csv));
  CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}) == 2);

  const auto announcements = receiver.messages("/jali/announce");
  REQUIRE_FALSE(announcements.empty());
  for (const auto& a : announcements) {
    REQUIRE(a.numbers.size() == 4);
    CHECK(a.numbers[2] == 30.0);        // fps
    CHECK(a.numbers[3] == latency_ms);  // look-ahead
  }
  double min_lag_ms = 1e9;
  std::size_t frames = 0;
  for (const auto& m : before) {
    if (m.address != "/jali/frame") continue;
    ++frames;
    min_lag_ms = std::min(min_lag_ms, static_cast<double>(m.arrival_unix_ns - m.tag_unix_ns) * 1e-6);
  }
  std::printf("jali live (JACK dummy, L %.0f ms): %zu frames before SIGINT, arrival - tag >= %.2f ms\n", latency_ms,
              frames, min_lag_ms);
  CHECK(frames >= 30);
  CHECK(min_lag_ms >= latency_ms - 1.0);
  std::filesystem::remove_all(dir);
}
