// Acceptance for every wire profile through `jali stream --osc`: liblo's `oscdump` (a real
// third-party receiver) captures the stream; its text output is parsed and checked against the
// CSV sink of the same run - addresses, type tags, frame count (= CSV rows), one Apply per frame
// (VMC transports), and every value: the CSV row passed through the profile's map
// (net/retarget_map.h), or the CSV row itself for native.
//
// Tolerance: the CSV prints %.6f and oscdump prints floats with %f, so each side is rounded to
// ±5e-7. A mapped channel sums weight × input, so its bound is 1e-6 × (1 + Σ|weight|) (CSV
// rounding through the map, float32 arithmetic and oscdump's rounding, with margin).
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/child_process.h"
#include "support/net_test_support.h"
#include "net/profile.h"
#include "net/retarget_map.h"
#include "tools/cli_support.h"

using jali::test::corpus;
using jali::test::run_jali;

namespace {

struct OscLine {
  std::string address;
  std::string types;
  std::vector<std::string> args;
};

// "<timetag> <address> <types> <arg> ..." (strings in double quotes, floats %f).
std::vector<OscLine> parse_oscdump(const std::string& text) {
  std::vector<OscLine> out;
  for (const std::string& line : jali::test::lines_of(text)) {
    std::istringstream in(line);
    std::string tag;
    OscLine l;
    if (!(in >> tag >> l.address) || l.address.empty() || l.address[0] != '/') continue;
    in >> l.types;
    // Arguments: numbers, or strings in double quotes (which may contain spaces).
    for (char ch; in >> std::ws && in.get(ch);) {
      std::string a;
      if (ch == '"') {
        std::getline(in, a, '"');
      } else {
        in.unget();
        in >> a;
      }
      l.args.push_back(a);
    }
    out.push_back(std::move(l));
  }
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Csv read_csv(const std::string& text) {
  Csv csv;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  const auto lines = jali::test::lines_of(text);
  REQUIRE(!lines.empty());
  csv.header = split(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    std::vector<double> row;
    for (const auto& c : split(lines[i])) row.push_back(std::stod(c));
    REQUIRE(row.size() == csv.header.size());
    csv.rows.push_back(row);
  }
  return csv;
}

// A CSV row (t, ja, li, jaw, visemes in table order) as a Frame.
jali::Frame frame_of(const std::vector<double>& row) {
  jali::Frame f;
  f.t = jali::MediaTime{row[0]};
  f.ja = static_cast<float>(row[1]);
  f.li = static_cast<float>(row[2]);
  f.jaw = static_cast<float>(row[3]);
  for (int v = 0; v < jali::kVisemeCount; ++v) f.visemes[static_cast<std::size_t>(v)] = static_cast<float>(row[4 + v]);
  return f;
}

struct Capture {
  std::vector<OscLine> lines;
  Csv csv;
};

// Runs jali stream on the corpus clip into oscdump and the CSV sink; returns both.
Capture stream_to_oscdump(const std::string& profile) {
  const jali::test::ScratchDir scratch("oscdump-" + profile);
  const auto& dir = scratch.path();
  const auto csv_path = dir / "frames.csv";
  const std::uint16_t port = jali::test::free_port();
  jali::test::Child dump({"oscdump", "-L", std::to_string(port)}, (dir / "oscdump.txt").string());
  REQUIRE(dump.started());
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // the receiver binds first
  const std::string base = corpus("espeak_bilabial");
  const auto r = run_jali("stream " + base + ".wav --phonemes " + base + ".TextGrid --latency 40 --realtime --osc 127.0.0.1:" +
                          std::to_string(port) + " --profile " + profile + " --csv " + csv_path.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the last datagrams are printed
  Capture c;
  c.lines = parse_oscdump(dump.output());
  dump.terminate();
  c.csv = read_csv(jali::test::read_file(csv_path));
  std::filesystem::remove_all(dir);
  return c;
}

double parse_number(const std::string& s) { return std::stod(s); }

}  // namespace

TEST_CASE("jali stream --profile native to oscdump: frames, visemes, sequence and announcements match the CSV",
          "[stream][osc][oscdump][devices_and_ports]") {
  const Capture c = stream_to_oscdump("native");
  const auto& rows = c.csv.rows;
  REQUIRE(rows.size() == 111);  // ceil(1.849 s × 60 fps)
  const std::string viseme_tags = "i" + std::string(jali::kVisemeCount, 'f');
  std::size_t frames = 0, visemes = 0, announces = 0, names = 0, seqs = 0, other = 0;
  long next_seq = 0;
  double max_err = 0.0;
  for (const OscLine& l : c.lines) {
    if (l.address == "/jali/seq") {
      REQUIRE(l.types == "i");
      CHECK(std::stol(l.args.at(0)) == next_seq);  // consecutive: nothing lost on loopback
      next_seq = std::stol(l.args.at(0)) + 1;
      ++seqs;
    } else if (l.address == "/jali/announce") {
      REQUIRE(l.types == "isiff");
      CHECK(l.args.at(0) == "1");  // protocol version
      CHECK(l.args.at(1).rfind("jali-rt", 0) == 0);
      CHECK(l.args.at(2) == std::to_string(jali::kVisemeCount));
      ++announces;
    } else if (l.address == "/jali/names") {
      REQUIRE(l.types == std::string(jali::kVisemeCount, 's'));
      for (int v = 0; v < jali::kVisemeCount; ++v) CHECK(l.args.at(v) == jali::kVisemeNames[v]);
      ++names;
    } else if (l.address == "/jali/frame") {
      REQUIRE(l.types == "ihdfff");
      REQUIRE(frames < rows.size());
      const auto& row = rows[frames];
      CHECK(l.args.at(0) == "0");
      CHECK(std::stoul(l.args.at(1)) == frames);
      for (int i = 0; i < 4; ++i) max_err = std::max(max_err, std::fabs(parse_number(l.args.at(2 + i)) - row[i]));
      ++frames;
    } else if (l.address == "/jali/visemes") {
      REQUIRE(l.types == viseme_tags);
      REQUIRE(visemes < rows.size());
      const auto& row = rows[visemes];
      CHECK(l.args.at(0) == "0");
      for (int v = 0; v < jali::kVisemeCount; ++v)
        max_err = std::max(max_err, std::fabs(parse_number(l.args.at(1 + v)) - row[4 + v]));
      ++visemes;
    } else {
      ++other;
    }
  }
  std::printf("\noscdump native: %zu /jali/frame, %zu /jali/visemes, %zu /jali/seq, %zu announcements, "
              "%zu other; CSV rows %zu; largest |oscdump - CSV| %.2g\n",
              frames, visemes, seqs, announces, other, rows.size(), max_err);
  CHECK(frames == rows.size());
  CHECK(visemes == rows.size());
  CHECK(announces == (rows.size() + 59) / 60);  // every 60 frames, from the first
  CHECK(names == announces);
  CHECK(seqs > 0);
  CHECK(other == 0);
  CHECK(max_err <= 1e-6);
}

TEST_CASE("jali stream --profile vmc1|arkit|oculus|arkit-osc|oculus-osc to oscdump: channels = CSV through the map",
          "[stream][osc][oscdump][devices_and_ports]") {
  for (const std::string profile : {"vmc1", "arkit", "oculus", "arkit-osc", "oculus-osc"}) {
    INFO("profile " << profile);
    const jali::net::ProfileSpec* spec = jali::net::find_profile(profile);
    REQUIRE(spec != nullptr);
    const jali::net::RetargetMap map = jali::net::RetargetMap::parse(spec->default_map, std::string(spec->map_file));
    const std::size_t n = map.channels();
    std::vector<double> tolerance(n);
    for (std::size_t ch = 0; ch < n; ++ch) {
      double w = 0.0;
      for (int j = 0; j < jali::net::kInputOne; ++j) w += std::fabs(map.matrix()(static_cast<Eigen::Index>(ch), j));
      tolerance[ch] = 1e-6 * (1.0 + w);
    }
    jali::net::Retargeter retarget(map);
    const bool vmc = spec->transport == jali::net::Transport::VmcBlend;

    const Capture c = stream_to_oscdump(profile);
    const auto& rows = c.csv.rows;
    REQUIRE(rows.size() == 111);
    std::size_t frame = 0, in_frame = 0, applies = 0, bad_lines = 0, excess = 0;
    double worst = 0.0;  // largest error relative to its channel's tolerance
    std::span<const float> expected;
    for (const OscLine& l : c.lines) {
      if (l.address == "/VMC/Ext/Blend/Apply") {
        CHECK(vmc);
        CHECK(l.types.empty());
        CHECK(in_frame == n);  // every channel of the frame came before its Apply
        ++applies;
        ++frame;
        in_frame = 0;
        continue;
      }
      if (frame >= rows.size()) {
        ++excess;
        continue;
      }
      if (in_frame == 0) expected = retarget.apply(frame_of(rows[frame]));
      REQUIRE(in_frame < n);
      const std::string& name = map.names()[in_frame];
      std::string value;
      if (vmc) {
        if (l.address != "/VMC/Ext/Blend/Val" || l.types != "sf" || l.args.size() != 2 || l.args[0] != name) {
          ++bad_lines;
          continue;
        }
        value = l.args[1];
      } else {
        if (l.address != std::string(spec->address_prefix) + name || l.types != "f" || l.args.size() != 1) {
          ++bad_lines;
          continue;
        }
        value = l.args[0];
      }
      const double err = std::fabs(parse_number(value) - expected[in_frame]);
      worst = std::max(worst, err / tolerance[in_frame]);
      if (++in_frame == n && !vmc) {
        ++frame;
        in_frame = 0;
      }
    }
    std::printf("\noscdump %s: %zu frames (CSV rows %zu), %zu channels each, %zu Apply, %zu unexpected lines; "
                "largest error %.3g of its tolerance\n",
                profile.c_str(), frame, rows.size(), n, applies, bad_lines + excess, worst);
    CHECK(frame == rows.size());
    CHECK(in_frame == 0);
    CHECK(bad_lines == 0);
    CHECK(excess == 0);
    CHECK(applies == (vmc ? rows.size() : 0));
    CHECK(worst <= 1.0);
  }
}
