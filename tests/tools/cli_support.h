#pragma once
// Helpers for tests that run the real `jali` binary: run a command line, capture its output
// and exit code; make temporary folders; write small WAV files.
#include <sndfile.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace jali::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("jali-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// True if a staged temporary of `target` (StagedFile's "<target>.part-<pid>") is left beside it.
inline bool staged_temporary_left(const std::filesystem::path& target) {
  const std::string prefix = target.filename().string() + ".part";
  for (const auto& e : std::filesystem::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
  return false;
}

// Runs `jali <args>` (args already quoted as needed) and captures stdout and stderr.
inline CommandResult run_jali(const std::string& args) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const auto out = dir / ("jali-cli-" + tag + ".out");
  const auto err = dir / ("jali-cli-" + tag + ".err");
  const std::string cmd = std::string(JALI_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

inline std::string corpus(const std::string& name) {
  return std::string(JALI_TEST_DATA) + "/corpus/" + name;
}

// A quiet noise floor (so the analysis has something that is not digital silence).
inline void write_noise_wav(const std::filesystem::path& path, double seconds, int rate = 16000) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  std::vector<float> x(static_cast<std::size_t>(seconds * rate));
  for (float& v : x) v = noise(rng);
  sf_write_float(f, x.data(), static_cast<sf_count_t>(x.size()));
  sf_close(f);
}

}  // namespace jali::test
