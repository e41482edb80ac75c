// FrameSender, the one OSC send path: frames handed over together go out together, and the
// measurement hook hears of each frame once its datagrams are sent, with the tag they carried.
#include <catch2/catch.hpp>

#include <vector>

#include "net/destinations.h"
#include "runtime/sinks/frame_sender.h"
#include "net/stream_monitor.h"
#include "support/net_test_support.h"
#include "runtime/rt/wall_clock.h"

using namespace jali;
using namespace jali::net;
using namespace jali::sinks;

namespace {

struct Heard {
  std::uint64_t index;
  std::uint64_t tag;
  std::int64_t sent_ns;
};

class Recorder final : public SendObserver {
 public:
  void on_sent(const Frame& frame, TimeTag tag, std::int64_t sent_ns) noexcept override {
    heard.push_back({frame.index, tag.ntp, sent_ns});
  }
  std::vector<Heard> heard;
};

}  // namespace

TEST_CASE("frame sender: each frame is sent with its presentation time and reported once sent", "[publisher]") {
  UdpSocket receiver = UdpSocket::bound(parse_endpoint("127.0.0.1:0"));
  Recorder recorder;
  recorder.heard.reserve(200);
  SenderConfig config;
  config.destinations = destinations_from_options({receiver.local_endpoint().to_string()}, {"native"}, {});
  config.observer = &recorder;
  FrameSender sender(std::move(config));
  CHECK(sender.destinations() == 1);

  // 100 frames handed over at once: more than one round (kMaxPending) of the sender.
  const std::int64_t before = rt::steady_now_ns();
  const std::int64_t first_present = before - 5'000'000;
  for (std::uint64_t k = 0; k < 100; ++k) {
    Frame f = test::make_frame(k, 3);
    sender.add(f, first_present + static_cast<std::int64_t>(k) * 16'666'667);
  }
  sender.flush();

  REQUIRE(recorder.heard.size() == 100);
  for (std::uint64_t k = 0; k < 100; ++k) {
    const Heard& h = recorder.heard[k];
    CHECK(h.index == k);
    CHECK(h.tag == TimeTag::from_unix_ns(sender.to_unix_ns(first_present + static_cast<std::int64_t>(k) * 16'666'667)).ntp);
    CHECK(h.sent_ns >= before);
    if (k > 0) CHECK(h.sent_ns >= recorder.heard[k - 1].sent_ns);
  }
  const PublisherStats st = sender.stats();
  CHECK(st.frames_submitted == 100);
  CHECK(st.frames_published == 100);
  CHECK(st.frames_dropped == 0);
  CHECK(st.datagrams_sent >= 100);  // the native profile announces the stream in its own datagrams
  CHECK(st.send_errors == 0);

  // What arrived carries those tags, in order.
  StreamMonitor monitor;
  std::vector<std::byte> buffer(65536);
  for (int tries = 0; tries < 200 && monitor.frames() < 100; ++tries) {
    const long n = receiver.receive(buffer, 50);
    if (n > 0) monitor.on_datagram(std::span<const std::byte>(buffer.data(), static_cast<std::size_t>(n)), rt::unix_now_ns());
  }
  monitor.finish();
  CHECK(monitor.report().frames == 100);
  CHECK(monitor.report().lost == 0);
}
