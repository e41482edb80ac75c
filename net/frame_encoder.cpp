#include "net/frame_encoder.h"

#include "coarticulation/vocabulary/input_error.h"

namespace jali::net {
namespace {
constexpr char kVisemeTypes[] = "iffffffffffffffffffffff";  // stream + one f per viseme
static_assert(sizeof(kVisemeTypes) - 1 >= 1 + kVisemeCount);
constexpr std::string_view kVisemeTypeTags{kVisemeTypes, 1 + kVisemeCount};
constexpr char kNameTypes[] = "sssssssssssssssssssssssss";
static_assert(sizeof(kNameTypes) - 1 >= kVisemeCount);
constexpr std::string_view kNameTypeTags{kNameTypes, kVisemeCount};
constexpr std::string_view kSourceName = "jali-rt 0.1.0";

RetargetMap default_map(const ProfileSpec& p) {
  return RetargetMap::parse(p.default_map, std::string("net/data/") + std::string(p.map_file));
}
}  // namespace

FrameEncoder::FrameEncoder(EncoderConfig config)
    : profile_(config.profile != nullptr ? config.profile : &native_profile()),
      config_(std::move(config)),
      buffer_(config_.max_datagram),
      writer_(std::span<std::byte>(buffer_)) {
  if (config_.max_datagram < 256 || config_.max_datagram > 65000)
    throw InputError("max datagram size " + std::to_string(config_.max_datagram) +
                     " bytes: expected 256..65000");
  if (profile_->transport == Transport::Native) {
    config_.sequence = true;
    if (config_.announce_every == 0) config_.announce_every = 1;
    return;
  }
  RetargetMap map = config_.map ? std::move(*config_.map) : default_map(*profile_);
  config_.map.reset();
  channel_names_ = map.names();
  for (const auto& n : channel_names_) addresses_.push_back(std::string(profile_->address_prefix) + n);
  retargeter_.emplace(std::move(map));
}

bool FrameEncoder::open_bundle(TimeTag tag) noexcept {
  writer_.reset();
  contents_ = 0;
  if (!writer_.begin_bundle(tag)) return false;
  if (config_.sequence) {
    writer_.begin_message("/jali/seq", "i");
    writer_.add_int32(static_cast<std::int32_t>(seq_));
    writer_.end_message();
  }
  return writer_.ok();
}

bool FrameEncoder::flush(DatagramSink& sink) noexcept {
  if (!writer_.end_bundle() || !writer_.complete()) return false;
  sink.on_datagram(writer_.packet());
  ++seq_;
  ++datagrams_;
  return true;
}

// Writes one message into the open bundle; when it does not fit, sends the bundle so far and
// writes the message into a fresh bundle with the same time tag.
template <class Write>
bool FrameEncoder::put(TimeTag tag, DatagramSink& sink, Write&& write) noexcept {
  const auto cp = writer_.checkpoint();
  if (write()) {
    ++contents_;
    return true;
  }
  if (!writer_.overflowed() || contents_ == 0) return false;  // misuse, or too big alone
  writer_.rollback(cp);
  if (!flush(sink) || !open_bundle(tag)) return false;
  if (!write()) return false;
  ++contents_;
  return true;
}

bool FrameEncoder::encode_announce(float latency_ms, TimeTag tag, DatagramSink& sink) noexcept {
  if (!open_bundle(tag)) return false;
  auto& w = writer_;
  const bool ok = put(tag, sink, [&] {
    return w.begin_message("/jali/announce", "isiff") && w.add_int32(kNativeProtocolVersion) &&
           w.add_string(kSourceName) && w.add_int32(kVisemeCount) && w.add_float32(config_.fps) &&
           w.add_float32(latency_ms) && w.end_message();
  }) && put(tag, sink, [&] {
    if (!w.begin_message("/jali/names", kNameTypeTags)) return false;
    for (const auto name : kVisemeNames)
      if (!w.add_string(name)) return false;
    return w.end_message();
  });
  return ok && flush(sink);
}

bool FrameEncoder::encode_native(const Frame& f, TimeTag tag, DatagramSink& sink) noexcept {
  // A look-ahead changed by a live control is announced with the first frame released under
  // it: a receiver that delays its sound by the announced value would otherwise stay out of sync.
  const bool restated = f.latency_us >= 0 && f.latency_us != announced_latency_us_;
  if (restated) announced_latency_us_ = f.latency_us;
  const float latency_ms =
      announced_latency_us_ >= 0 ? static_cast<float>(announced_latency_us_ / 1000.0) : config_.latency_ms;
  if ((restated || frames_ % config_.announce_every == 0) && !encode_announce(latency_ms, tag, sink))
    return false;
  if (!open_bundle(tag)) return false;
  auto& w = writer_;
  const auto stream = static_cast<std::int32_t>(f.stream);
  const bool ok = put(tag, sink, [&] {
    return w.begin_message("/jali/frame", "ihdfff") && w.add_int32(stream) &&
           w.add_int64(static_cast<std::int64_t>(f.index)) && w.add_double(f.t.seconds) &&
           w.add_float32(f.ja) && w.add_float32(f.li) && w.add_float32(f.jaw) && w.end_message();
  }) && put(tag, sink, [&] {
    if (!w.begin_message("/jali/visemes", kVisemeTypeTags) || !w.add_int32(stream)) return false;
    for (const float v : f.visemes)
      if (!w.add_float32(v)) return false;
    return w.end_message();
  });
  return ok && flush(sink);
}

bool FrameEncoder::encode_mapped(const Frame& f, TimeTag tag, DatagramSink& sink) noexcept {
  const auto values = retargeter_->apply(f);
  if (!open_bundle(tag)) return false;
  auto& w = writer_;
  const bool vmc = profile_->transport == Transport::VmcBlend;
  for (std::size_t c = 0; c < values.size(); ++c) {
    const bool ok = vmc ? put(tag, sink, [&] {
      return w.begin_message("/VMC/Ext/Blend/Val", "sf") && w.add_string(channel_names_[c]) &&
             w.add_float32(values[c]) && w.end_message();
    })
                        : put(tag, sink, [&] {
      return w.begin_message(addresses_[c], "f") && w.add_float32(values[c]) && w.end_message();
    });
    if (!ok) return false;
  }
  if (vmc && !put(tag, sink, [&] { return w.begin_message("/VMC/Ext/Blend/Apply", "") && w.end_message(); }))
    return false;
  return flush(sink);
}

int FrameEncoder::encode(const Frame& frame, TimeTag tag, DatagramSink& sink) noexcept {
  datagrams_ = 0;
  const bool ok = profile_->transport == Transport::Native ? encode_native(frame, tag, sink)
                                                           : encode_mapped(frame, tag, sink);
  ++frames_;
  return ok ? datagrams_ : -1;
}

}  // namespace jali::net
