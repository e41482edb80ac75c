// net/: cost per frame of encoding each profile (retargeting included) and of decoding packets.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "net/frame_encoder.h"
#include "net/ingest.h"
#include "net/osc_reader.h"

namespace {

using namespace jali;
using namespace jali::net;

Frame bench_frame(std::uint64_t k) {
  Frame f;
  f.index = k;
  f.t = MediaTime{static_cast<double>(k) / 60.0};
  f.ja = 0.6f;
  f.li = 0.4f;
  f.jaw = 0.35f;
  for (int v = 0; v < kVisemeCount; ++v)
    f.visemes[static_cast<std::size_t>(v)] = static_cast<float>(0.5 + 0.5 * std::sin(0.1 * static_cast<double>(k) + v));
  return f;
}

struct CountBytes final : DatagramSink {
  std::size_t bytes = 0;
  void on_datagram(std::span<const std::byte> d) noexcept override { bytes += d.size(); }
};

void BM_EncodeFrame(benchmark::State& state, const char* profile) {
  EncoderConfig c;
  c.profile = find_profile(profile);
  FrameEncoder enc(c);
  CountBytes sink;
  std::uint64_t k = 0;
  for (auto _ : state) {
    const int n = enc.encode(bench_frame(k++), TimeTag::from_unix_ns(1'765'000'000'000'000'000), sink);
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(sink.bytes));
}
BENCHMARK_CAPTURE(BM_EncodeFrame, native, "native");
BENCHMARK_CAPTURE(BM_EncodeFrame, vmc, "vmc");
BENCHMARK_CAPTURE(BM_EncodeFrame, arkit, "arkit");
BENCHMARK_CAPTURE(BM_EncodeFrame, oculus, "oculus");

void BM_Retarget(benchmark::State& state) {
  Retargeter r(RetargetMap::parse(find_profile("arkit")->default_map, "arkit.map"));
  const Frame f = bench_frame(3);
  for (auto _ : state) benchmark::DoNotOptimize(r.apply(f).data());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Retarget);

struct Keep final : DatagramSink {
  std::vector<std::byte> last;
  void on_datagram(std::span<const std::byte> d) noexcept override { last.assign(d.begin(), d.end()); }
};
struct Touch final : OscHandler {
  float sum = 0;
  void on_message(const OscMessage& m, TimeTag) noexcept override {
    auto r = m.reader();
    while (!r.done()) sum += static_cast<float>(r.next().as_double());
  }
};

void BM_DecodeNativeFrame(benchmark::State& state) {
  EncoderConfig c;
  FrameEncoder enc(c);
  Keep keep;
  enc.encode(bench_frame(1), TimeTag::from_unix_ns(1), keep);  // announcement
  enc.encode(bench_frame(2), TimeTag::from_unix_ns(1), keep);  // the frame
  Touch t;
  for (auto _ : state) benchmark::DoNotOptimize(decode_osc(keep.last, t));
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(keep.last.size()));
}
BENCHMARK(BM_DecodeNativeFrame);

struct Null final : IngestSink {
  void on_phoneme(const IngestPhoneme&) noexcept override {}
  void on_control(const IngestControl&) noexcept override {}
};

void BM_DecodePhonemeEvent(benchmark::State& state) {
  std::array<std::byte, 128> buf{};
  OscWriter w(buf);
  w.begin_message("/jali/phoneme", "isffiii");
  w.add_int32(0), w.add_string("AH1"), w.add_float32(2.54f), w.add_float32(2.83f), w.add_int32(-1),
      w.add_int32(3), w.add_int32(1), w.end_message();
  Null sink;
  IngestCounters n;
  for (auto _ : state) decode_ingest(w.packet(), sink, n);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DecodePhonemeEvent);

}  // namespace
