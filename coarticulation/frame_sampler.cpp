#include "coarticulation/frame_sampler.h"

#include <algorithm>
#include <span>

namespace jali {

FrameSampler::FrameSampler(const ModelParams& params, const VisemeTable& table,
                           std::size_t pulses_per_channel)
    : params_(params), table_(table), per_channel_(pulses_per_channel),
      pool_(static_cast<std::size_t>(kChannelCount) * pulses_per_channel) {
  params_.validate();
}

void FrameSampler::put(int channel, const Pulse& p) noexcept {
  std::uint32_t& size = sizes_[static_cast<std::size_t>(channel)];
  if (size == per_channel_) {
    ++dropped_;
    return;
  }
  pulses_of(channel)[size++] = p;
}

void FrameSampler::add(const Articulation& a) noexcept {
  for_each_pulse(a, table_, params_, [this](int ch, const Pulse& p) { put(ch, p); });
}

void FrameSampler::add(const Constraint& c) noexcept {
  for_each_pulse(c, table_, [this](int ch, const Pulse& p) { put(ch, p); });
}

void FrameSampler::sample(MediaTime t, float ja, float li, Frame& out) noexcept {
  const double x = t.seconds;
  for (int ch = 0; ch < kChannelCount; ++ch) {
    std::uint32_t& size = sizes_[static_cast<std::size_t>(ch)];
    Pulse* pulses = pulses_of(ch);
    // Release pulses that ended: sampling times never go back. Order is kept (stable), so the
    // deciding pulse on ties is the same as offline.
    std::uint32_t w = 0;
    for (std::uint32_t r = 0; r < size; ++r)
      if (pulses[r].t3 > x) pulses[w++] = pulses[r];
    size = w;
    const double v = channel_value(std::span<const Pulse>(pulses, size), x);
    if (ch == kJawChannel)
      out.jaw = static_cast<float>(ja * v);
    else
      out.visemes[static_cast<std::size_t>(ch)] = static_cast<float>(v);
  }
  out.t = t;
  out.ja = ja;
  out.li = li;
}

void FrameSampler::reset() noexcept {
  sizes_.fill(0);
  dropped_ = 0;
}

void FrameSampler::assign_pulses(const FrameSampler& other) noexcept {
  for (int ch = 0; ch < kChannelCount; ++ch) {
    const std::uint32_t held = other.sizes_[static_cast<std::size_t>(ch)];
    const auto kept = static_cast<std::uint32_t>(std::min<std::size_t>(held, per_channel_));
    sizes_[static_cast<std::size_t>(ch)] = kept;
    dropped_ += held - kept;
    std::copy_n(other.pulses_of(ch), kept, pulses_of(ch));
  }
}

std::size_t FrameSampler::active() const noexcept {
  std::size_t n = 0;
  for (const std::uint32_t held : sizes_) n += held;
  return n;
}

}  // namespace jali
