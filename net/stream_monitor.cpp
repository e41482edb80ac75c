#include "net/stream_monitor.h"

#include <algorithm>
#include <cmath>

#include "coarticulation/vocabulary/viseme.h"
#include "net/osc_reader.h"

namespace jali::net {

class MonitorHandler final : public OscHandler {
 public:
  MonitorHandler(StreamMonitor& m, std::int64_t arrival) : m_(m), arrival_(arrival) {}

  void on_message(const OscMessage& msg, TimeTag tag) noexcept override {
    const std::string_view a = msg.address();
    auto r = msg.reader();
    MonitoredFrame& f = m_.pending_;
    if (a == "/jali/seq" && msg.types() == "i") {
      const auto seq = static_cast<std::uint32_t>(r.next().i);
      ++m_.sequenced_;
      if (m_.last_seq_) {
        const std::uint32_t gap = seq - *m_.last_seq_;  // modulo 2^32: wrap-around is fine
        if (gap == 0 || gap > 0x80000000u) {
          ++m_.reordered_;
          return;
        }
        m_.lost_ += gap - 1;
      }
      m_.last_seq_ = seq;
      return;
    }
    if (a == "/jali/announce") {
      ++m_.announcements_;
      return;
    }
    if (a == "/jali/names") {
      m_.native_names_.clear();
      while (!r.done()) m_.native_names_.emplace_back(r.next().s);
      return;
    }
    // A message of a new frame while a frame of an end-marker-less profile is pending.
    if (m_.pending_open_ && f.kind == MonitoredFrame::Kind::Address && !(f.tag == tag))
      m_.complete(m_.pending_arrival_);
    if (!m_.pending_open_) {
      f = MonitoredFrame{};
      f.tag = tag;
      m_.pending_open_ = true;
    }
    if (a == "/jali/frame" && msg.types() == "ihdfff") {
      f.kind = MonitoredFrame::Kind::Native;
      f.stream = static_cast<std::uint32_t>(r.next().i);
      f.index = r.next().h;
      f.t = r.next().d;
      f.ja = r.next().f;
      f.li = r.next().f;
      f.jaw = r.next().f;
      f.has_frame_message = true;
      return;
    }
    if (a == "/jali/visemes" && !msg.types().empty() && msg.types()[0] == 'i') {
      f.kind = MonitoredFrame::Kind::Native;
      r.next();
      std::size_t k = 0;
      while (!r.done()) {
        const OscArgument v = r.next();
        std::string name = k < m_.native_names_.size() ? m_.native_names_[k]
                           : k < kVisemeNames.size()   ? std::string(kVisemeNames[k])
                                                       : "v" + std::to_string(k);
        f.values.emplace_back(std::move(name), static_cast<float>(v.as_double()));
        ++k;
      }
      m_.complete(arrival_);
      return;
    }
    if (a == "/VMC/Ext/Blend/Val" && msg.types() == "sf") {
      f.kind = MonitoredFrame::Kind::Vmc;
      const std::string_view name = r.next().s;
      f.values.emplace_back(std::string(name), r.next().f);
      return;
    }
    if (a == "/VMC/Ext/Blend/Apply") {
      f.kind = MonitoredFrame::Kind::Vmc;
      m_.complete(arrival_);
      return;
    }
    if (msg.types() == "f") {
      f.kind = MonitoredFrame::Kind::Address;
      f.values.emplace_back(std::string(a), r.next().f);
    }
  }

 private:
  StreamMonitor& m_;
  std::int64_t arrival_;
};

void StreamMonitor::on_datagram(std::span<const std::byte> datagram, std::int64_t arrival_unix_ns) {
  ++datagrams_;
  MonitorHandler h(*this, arrival_unix_ns);
  if (decode_osc(datagram, h) != OscError::None) ++malformed_;
  if (pending_open_) pending_arrival_ = arrival_unix_ns;
}

void StreamMonitor::finish() {
  if (pending_open_) complete(pending_arrival_);
}

void StreamMonitor::complete(std::int64_t arrival) {
  pending_.arrival_unix_ns = arrival;
  pending_open_ = false;
  if (frames_ == 0) first_arrival_ = arrival;
  last_arrival_ = arrival;
  ++frames_;
  if (pending_.tag.ntp > 1) {  // a real time tag (1 = "immediately")
    const std::int64_t tag = pending_.tag.to_unix_ns();
    latency_ms_.push_back(static_cast<double>(arrival - tag) * 1e-6);
    auto it = last_by_stream_.find(pending_.stream);
    if (it != last_by_stream_.end()) {
      const double d = static_cast<double>((arrival - it->second.first) - (tag - it->second.second));
      jitter_ms_.push_back(std::abs(d) * 1e-6);
    }
    last_by_stream_[pending_.stream] = {arrival, tag};
  }
  if (on_frame_) on_frame_(pending_);
}

namespace {
std::optional<double> percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  // Nearest-rank percentile.
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}
}  // namespace

StreamReport StreamMonitor::report() const {
  StreamReport r;
  r.frames = frames_;
  r.datagrams = datagrams_;
  r.malformed = malformed_;
  r.sequenced = sequenced_;
  r.lost = lost_;
  r.reordered = reordered_;
  r.announcements = announcements_;
  r.seconds = static_cast<double>(last_arrival_ - first_arrival_) * 1e-9;
  if (frames_ > 1 && r.seconds > 0) r.rate_fps = static_cast<double>(frames_ - 1) / r.seconds;
  r.jitter_p50_ms = percentile(jitter_ms_, 50);
  r.jitter_p99_ms = percentile(jitter_ms_, 99);
  r.jitter_max_ms = percentile(jitter_ms_, 100);
  r.latency_p50_ms = percentile(latency_ms_, 50);
  r.latency_p99_ms = percentile(latency_ms_, 99);
  return r;
}

}  // namespace jali::net
