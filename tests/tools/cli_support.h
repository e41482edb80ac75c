#pragma once
// Helpers for the tests of the command line, beside the shared ones they include (the `jali`
// runner, files, test data, scratch folders): staged temporaries, small WAV files.
#include <sndfile.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "support/files.h"
#include "support/jali_command.h"
#include "support/scratch_dir.h"
#include "support/test_data.h"

namespace jali::test {

// True if a staged temporary of `target` (StagedFile's "<target>.part-<pid>") is left beside it.
inline bool staged_temporary_left(const std::filesystem::path& target) {
  const std::string prefix = target.filename().string() + ".part";
  for (const auto& e : std::filesystem::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
  return false;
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
