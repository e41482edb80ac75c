// Every output file goes through StagedFile (staged_file.h): a temporary beside the target,
// renamed over it only when complete, removed when the write fails. The WAV writer too.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/audio_file.h"
#include "runtime/formats/staged_file.h"
#include "runtime/formats/wav_writer.h"
#include "support/scratch_dir.h"
#include "test_helpers.h"

using namespace jali;
namespace fs = std::filesystem;

namespace {

// The names in `dir`, so a check can say what was left behind.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<float> tone(std::size_t n, int rate) {
  std::vector<float> s(n);
  for (std::size_t i = 0; i < n; ++i)
    s[i] = 0.5f * static_cast<float>(std::sin(2.0 * M_PI * 440.0 * i / rate));
  return s;
}

}  // namespace

TEST_CASE("a StagedFile shows nothing until committed, and leaves nothing when abandoned",
          "[sources][staged]") {
  const jali::test::ScratchDir scratch("staged-abandon");
  const fs::path& dir = scratch.path();
  const fs::path target = dir / "out.txt";
  {
    StagedFile f(target.string());
    f.append("half of it");
    CHECK_FALSE(fs::exists(target));  // only the temporary exists while writing
    CHECK(entries(dir).size() == 1);
  }  // destroyed uncommitted: an error path
  CHECK(entries(dir).empty());
  {
    StagedFile f(target.string());
    f.append("all of it");
    f.commit();
  }
  CHECK(test::read_file(target.string()) == "all of it");
  CHECK(entries(dir) == std::vector<std::string>{"out.txt"});
  fs::remove_all(dir);
}

TEST_CASE("a StagedFile that cannot be moved into place leaves no temporary", "[sources][staged]") {
  const jali::test::ScratchDir scratch("staged-blocked");
  const fs::path& dir = scratch.path();
  const fs::path target = dir / "out.txt";
  fs::create_directories(target / "occupied");  // a non-empty directory: rename() refuses it
  {
    StagedFile f(target.string());
    f.append("text");
    CHECK_THROWS_AS(f.commit(), InputError);
  }
  CHECK(entries(dir) == std::vector<std::string>{"out.txt"});
  CHECK(fs::is_directory(target / "occupied"));
  fs::remove_all(dir);
}

TEST_CASE("write_wav_file writes a 16-bit WAV that reads back", "[sources][staged][wav]") {
  const jali::test::ScratchDir scratch("staged-wav");
  const fs::path& dir = scratch.path();
  const fs::path target = dir / "say.wav";
  const std::vector<float> samples = tone(22050, 22050);
  write_wav_file(target.string(), samples, 22050);
  CHECK(entries(dir) == std::vector<std::string>{"say.wav"});
  const AudioClip clip = read_audio_file(target.string());
  CHECK(clip.sample_rate == 22050);
  REQUIRE(clip.samples.size() == samples.size());
  for (std::size_t i = 0; i < samples.size(); i += 97)
    CHECK(std::abs(clip.samples[i] - samples[i]) <= 1.0f / 32768.0f);
  CHECK(fs::file_size(target) == 44 + 2 * samples.size());  // a plain RIFF header, then the samples
  fs::remove_all(dir);
}

TEST_CASE("a failed WAV write leaves no temporary and no half file", "[sources][staged][wav]") {
  const std::vector<float> samples = tone(4096, 22050);
  SECTION("the target cannot be replaced") {
    const jali::test::ScratchDir scratch("staged-wav-blocked");
    const fs::path& dir = scratch.path();
    const fs::path target = dir / "say.wav";
    fs::create_directories(target / "occupied");
    CHECK_THROWS_AS(write_wav_file(target.string(), samples, 22050), InputError);
    CHECK(entries(dir) == std::vector<std::string>{"say.wav"});
    CHECK(fs::is_directory(target / "occupied"));
    fs::remove_all(dir);
  }
  SECTION("the audio cannot be encoded: an earlier file stays as it was") {
    const jali::test::ScratchDir scratch("staged-wav-encode");
    const fs::path& dir = scratch.path();
    const fs::path target = dir / "say.wav";
    std::ofstream(target) << "earlier";
    CHECK_THROWS_AS(write_wav_file(target.string(), samples, 0), InputError);
    CHECK(entries(dir) == std::vector<std::string>{"say.wav"});
    CHECK(test::read_file(target.string()) == "earlier");
    fs::remove_all(dir);
  }
  SECTION("the folder does not exist") {
    const jali::test::ScratchDir scratch("staged-wav-missing");
    const fs::path& dir = scratch.path();
    CHECK_THROWS_AS(write_wav_file((dir / "no" / "say.wav").string(), samples, 22050), InputError);
    CHECK(entries(dir).empty());
    fs::remove_all(dir);
  }
}

TEST_CASE("a special file (a FIFO here, /dev/null alike) is written in place, never replaced",
          "[sources][staged]") {
  const jali::test::ScratchDir scratch("staged-fifo");
  const fs::path& dir = scratch.path();
  const fs::path fifo = dir / "out.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    received.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  {
    StagedFile out(fifo.string());
    out.append("t,ja,li\n");
    out.append("0.000,0.5,0.5\n");
    out.commit();
  }
  reader.join();
  CHECK(received == "t,ja,li\n0.000,0.5,0.5\n");
  CHECK(fs::is_fifo(fifo));                                     // still the FIFO
  CHECK(entries(dir) == std::vector<std::string>{"out.fifo"});  // nothing staged beside it
}

TEST_CASE("a symbolic link stays a link, and an existing file keeps its permissions", "[sources][staged]") {
  const jali::test::ScratchDir scratch("staged-link");
  const fs::path& dir = scratch.path();
  const fs::path target = dir / "frames.csv", link = dir / "latest.csv";
  { std::ofstream(target) << "old\n"; }
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write);  // 0600
  fs::create_symlink(target.filename(), link);
  {
    StagedFile out(link.string());
    out.append("new\n");
    out.commit();
  }
  CHECK(fs::is_symlink(link));
  CHECK(test::read_file(target.string()) == "new\n");
  CHECK((fs::status(target).permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write));
  CHECK(entries(dir) == std::vector<std::string>{"frames.csv", "latest.csv"});
}

TEST_CASE("after a failed write nothing is committed: the previous file stays as it was", "[sources][staged]") {
  const jali::test::ScratchDir scratch("staged-failed");
  const fs::path& dir = scratch.path();
  const fs::path target = dir / "frames.csv";
  { std::ofstream(target) << "the previous output\n"; }
  // A file size limit makes the writes fail as a full disk would (EFBIG instead of ENOSPC).
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old_limit{};
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &old_limit) == 0);
  rlimit small = old_limit;
  small.rlim_cur = 64 * 1024;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
  {
    StagedFile out(target.string());
    const std::string block(256 * 1024, 'x');
    CHECK_THROWS_AS(out.append(block), InputError);
    CHECK_THROWS_AS(out.append("more\n"), InputError);  // a caller that carries on is refused
    CHECK_THROWS_WITH(out.commit(), Catch::Contains("an earlier write failed"));
  }
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &old_limit) == 0);
  CHECK(test::read_file(target.string()) == "the previous output\n");
  CHECK(entries(dir) == std::vector<std::string>{"frames.csv"});  // no temporary left
  // A device that fails its writes (/dev/full) is written in place, and stays a device.
  if (fs::exists("/dev/full")) {
    StagedFile full("/dev/full");
    CHECK_THROWS_AS(full.append(std::string(256 * 1024, 'x')), InputError);
    CHECK_THROWS_AS(full.commit(), InputError);
    CHECK(fs::is_character_file("/dev/full"));
  }
}
