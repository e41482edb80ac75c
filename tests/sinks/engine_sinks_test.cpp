// Frame sinks and their runner: delivery order, bounded queues that drop and count when a sink
// stalls, failing sinks, and the file formats (CSV identical to the offline exporter, JSON lines).
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "runtime/formats/csv_exporter.h"
#include "runtime/sinks/csv_sink.h"
#include "runtime/sinks/jsonl_sink.h"
#include "runtime/sinks/memory_sink.h"
#include "runtime/sinks/sink_runner.h"
#include "support/files.h"
#include "support/scratch_dir.h"

using namespace jali;
using namespace jali::sinks;
using jali::test::read_file;

namespace {

Frame make_frame(std::uint32_t stream, std::uint64_t index) {
  Frame f;
  f.stream = stream;
  f.index = index;
  f.t = MediaTime(static_cast<double>(index) / 60.0);
  f.ja = 0.25f + 0.001f * static_cast<float>(index % 100);
  f.li = 0.5f;
  f.jaw = 0.125f;
  f.visemes[static_cast<std::size_t>(index % kVisemeCount)] = 0.75f;
  f.audio_arrival_ns = 1000 + static_cast<std::int64_t>(index);
  f.emit_ns = 2000 + static_cast<std::int64_t>(index);
  f.present_ns = 3000 + static_cast<std::int64_t>(index);
  f.latency_us = 40000;
  return f;
}

// A sink whose write() blocks until released: a stalled network peer or disk.
class StallingSink final : public FrameSink {
 public:
  void write(std::span<const Frame> frames) override {
    std::unique_lock lock(m_);
    entered_ = true;
    cv_.notify_all();
    cv_.wait(lock, [&] { return released_; });
    inner_.write(frames);
  }
  void close() override { inner_.close(); }
  void wait_entered() {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return entered_; });
  }
  void release() {
    std::lock_guard lock(m_);
    released_ = true;
    cv_.notify_all();
  }
  MemorySink inner_;

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool entered_ = false;
  bool released_ = false;
};

class ThrowingSink final : public FrameSink {
 public:
  void write(std::span<const Frame>) override { throw std::runtime_error("disk full"); }
  void close() override { closed = true; }
  bool closed = false;
};

}  // namespace

TEST_CASE("sink runner delivers every frame of every producer in order, then closes", "[engine][sinks]") {
  MemorySink sink;
  {
    SinkRunner runner(sink, 2, 4096);
    runner.start();
    std::atomic<int> refused{0};  // Catch2 assertions are not thread-safe: count, check after join
    std::thread a([&] {
      for (std::uint64_t i = 0; i < 3000; ++i) {
        if (!runner.try_push(0, make_frame(0, i))) ++refused;
        if (i % 16 == 0) runner.notify();
      }
      runner.notify();
    });
    std::thread b([&] {
      for (std::uint64_t i = 0; i < 3000; ++i) {
        if (!runner.try_push(1, make_frame(7, i))) ++refused;
        if (i % 16 == 0) runner.notify();
      }
      runner.notify();
    });
    a.join();
    b.join();
    runner.stop();
    CHECK(refused.load() == 0);
    CHECK(runner.dropped_frames() == 0);
    CHECK(runner.written_frames() == 6000);
    CHECK_FALSE(runner.error());
  }
  CHECK(sink.closed());
  for (std::uint32_t s : {0u, 7u}) {
    CHECK(sink.check(s).frames == 3000);
    CHECK(sink.check(s).index_breaks == 0);
    CHECK(sink.check(s).invalid_values == 0);
  }
}

TEST_CASE("a stalled sink fills its bounded queue: the producer drops and counts, nothing blocks",
          "[engine][sinks][fault]") {
  StallingSink sink;
  SinkRunner runner(sink, 1, 100);
  runner.start();
  REQUIRE(runner.try_push(0, make_frame(0, 0)));
  runner.notify();
  sink.wait_entered();  // the sink thread is now stuck inside write() with frame 0

  // The queue holds `capacity` frames (moodycamel rounds up to its block size), never more.
  std::uint64_t accepted = 0;
  std::uint64_t refused = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t i = 1; i <= 2000; ++i) {
    if (runner.try_push(0, make_frame(0, i)))
      ++accepted;
    else
      ++refused;
  }
  const auto push_time = std::chrono::steady_clock::now() - t0;
  CHECK(accepted >= 100);
  CHECK(accepted < 1000);
  CHECK(refused == 2000 - accepted);
  CHECK(runner.dropped_frames() == refused);
  CHECK(push_time < std::chrono::seconds(1));  // never waited for the sink

  sink.release();
  // The runner recovers: once the sink drains, frames are accepted again.
  bool accepted_again = false;
  for (int tries = 0; tries < 2000 && !accepted_again; ++tries) {
    accepted_again = runner.try_push(0, make_frame(0, 5000));
    if (!accepted_again) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  CHECK(accepted_again);
  runner.notify();
  runner.stop();
  // What arrived is valid: in order, with one visible jump where the drops were.
  const StreamCheck& c = sink.inner_.check(0);
  CHECK(c.frames == 2 + accepted);
  CHECK(c.invalid_values == 0);
  CHECK(c.index_breaks == (refused > 0 ? 1u : 0u));
  const auto& frames = sink.inner_.frames(0);
  for (std::size_t i = 1; i + 1 < frames.size(); ++i) CHECK(frames[i].index == i);
  CHECK(frames.back().index == 5000);
}

TEST_CASE("a failing sink is reported, its frames counted as dropped, and it is still closed",
          "[engine][sinks][fault]") {
  ThrowingSink sink;
  SinkRunner runner(sink, 1, 64);
  runner.start();
  for (std::uint64_t i = 0; i < 10; ++i) runner.try_push(0, make_frame(0, i));
  runner.notify();
  runner.stop();
  REQUIRE(runner.error());
  CHECK(*runner.error() == "disk full");
  CHECK(runner.dropped_frames() == 10);
  CHECK(runner.written_frames() == 0);
  CHECK(sink.closed);
}

TEST_CASE("sink runner refuses bad sizes", "[engine][sinks]") {
  MemorySink sink;
  CHECK_THROWS_AS(SinkRunner(sink, 0, 10), std::invalid_argument);
  CHECK_THROWS_AS(SinkRunner(sink, 1, 0), std::invalid_argument);
}

TEST_CASE("CSV sink writes per stream exactly what the offline exporter writes, atomically",
          "[engine][sinks][csv]") {
  const jali::test::ScratchDir scratch("sinks-csv");
  const auto& dir = scratch.path();
  const auto p0 = dir / "a.csv";
  const auto p1 = dir / "b.csv";
  std::vector<Frame> s0, s1, mixed;
  for (std::uint64_t i = 0; i < 50; ++i) {
    s0.push_back(make_frame(0, i));
    s1.push_back(make_frame(1, i));
    mixed.push_back(s0.back());
    mixed.push_back(s1.back());
  }
  {
    CsvSink sink({{0u, p0.string()}, {1u, p1.string()}});
    sink.write(std::span<const Frame>(mixed).first(31));
    sink.write(std::span<const Frame>(mixed).subspan(31));
    CHECK_FALSE(std::filesystem::exists(p0));  // nothing visible before the commit
    sink.close();
  }
  CHECK(read_file(p0) == frames_to_csv(s0));
  CHECK(read_file(p1) == frames_to_csv(s1));
  CHECK(std::distance(std::filesystem::directory_iterator(dir), {}) == 2);  // no temp file left
  std::filesystem::remove_all(dir);
}

TEST_CASE("a CSV sink that is never closed leaves no file behind", "[engine][sinks][csv][fault]") {
  const jali::test::ScratchDir scratch("sinks-csv-abort");
  const auto& dir = scratch.path();
  {
    CsvSink sink({{0u, (dir / "x.csv").string()}});
    std::vector<Frame> f{make_frame(0, 0)};
    sink.write(f);
  }
  CHECK(std::filesystem::is_empty(dir));
  CHECK_THROWS(CsvSink({{0u, (dir / "no" / "such" / "dir.csv").string()}}));
  std::filesystem::remove_all(dir);
}

TEST_CASE("per-stream CSV paths", "[engine][sinks][csv]") {
  CHECK(per_stream_path("out.csv", 0, 1) == "out.csv");
  CHECK(per_stream_path("out.csv", 3, 4) == "out.s3.csv");
  CHECK(per_stream_path("dir.v2/out", 1, 2) == "dir.v2/out.s1");
  CHECK(per_stream_path("/tmp/a.b/c.csv", 0, 2) == "/tmp/a.b/c.s0.csv");
}

TEST_CASE("JSON-lines sink writes one parseable object per frame with every field", "[engine][sinks][jsonl]") {
  const jali::test::ScratchDir scratch("sinks-jsonl");
  const auto& dir = scratch.path();
  const auto path = dir / "f.jsonl";
  {
    JsonLinesSink sink(path.string());
    std::vector<Frame> frames{make_frame(2, 0), make_frame(2, 1), make_frame(3, 0), make_frame(3, 1)};
    // The widest instants (20 characters each) still make a whole line.
    frames[3].audio_arrival_ns = frames[3].emit_ns = frames[3].present_ns = INT64_MIN;
    frames[3].latency_us = INT32_MIN;
    frames[2].latency_us = -1;  // released without a look-ahead (offline)
    sink.write(frames);
    sink.close();
  }
  std::ifstream in(path);
  std::string line;
  std::vector<nlohmann::json> rows;
  while (std::getline(in, line)) rows.push_back(nlohmann::json::parse(line));
  REQUIRE(rows.size() == 4);
  const Frame f = make_frame(2, 1);
  CHECK(rows[1]["stream"] == 2);
  CHECK(rows[1]["frame"] == 1);
  CHECK(rows[1]["t"].get<double>() == Approx(f.t.seconds).margin(1e-6));
  CHECK(rows[1]["ja"].get<double>() == Approx(f.ja).margin(1e-6));
  CHECK(rows[1]["visemes"].size() == static_cast<std::size_t>(kVisemeCount));
  CHECK(rows[1]["visemes"][std::string(kVisemeNames[1])].get<double>() == Approx(0.75));
  CHECK(rows[1]["audio_arrival_ns"] == f.audio_arrival_ns);
  CHECK(rows[1]["emit_ns"] == f.emit_ns);
  CHECK(rows[1]["present_ns"] == f.present_ns);  // what the OSC time tag is made from
  CHECK(rows[2]["stream"] == 3);
  CHECK(rows[1]["latency_us"] == 40000);  // the look-ahead the frame was released with
  CHECK(rows[2]["latency_us"] == -1);
  CHECK(rows[3]["present_ns"] == INT64_MIN);
  CHECK(rows[3]["latency_us"] == INT32_MIN);
  std::filesystem::remove_all(dir);
}

TEST_CASE("memory sink flags invalid values and index breaks", "[engine][sinks]") {
  MemorySink sink(false);
  std::vector<Frame> frames{make_frame(0, 0), make_frame(0, 1), make_frame(0, 3)};
  frames[1].ja = std::numeric_limits<float>::quiet_NaN();
  frames[2].visemes[0] = 1.5f;
  sink.write(frames);
  CHECK(sink.check(0).frames == 3);
  CHECK(sink.check(0).index_breaks == 1);
  CHECK(sink.check(0).invalid_values == 2);
  CHECK(sink.frames(0).empty());  // keep_frames = false
}
