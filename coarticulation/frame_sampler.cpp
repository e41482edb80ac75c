#include "coarticulation/frame_sampler.h"

#include <algorithm>
#include <span>

namespace jali {

FrameSampler::FrameSampler(const ModelParams& params, const VisemeTable& table,
                           std::size_t pulses_per_channel)
    : params_(params), table_(table) {
  params_.validate();
  for (auto& c : channels_) c.pulses.resize(pulses_per_channel);
}

void FrameSampler::put(int channel, const Pulse& p) noexcept {
  Channel& c = channels_[static_cast<std::size_t>(channel)];
  if (c.size == c.pulses.size()) {
    ++dropped_;
    return;
  }
  c.pulses[c.size++] = p;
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
    Channel& c = channels_[static_cast<std::size_t>(ch)];
    // Release pulses that ended: sampling times never go back. Order is kept (stable), so the
    // deciding pulse on ties is the same as offline.
    std::size_t w = 0;
    for (std::size_t r = 0; r < c.size; ++r)
      if (c.pulses[r].t3 > x) c.pulses[w++] = c.pulses[r];
    c.size = w;
    const double v = channel_value(std::span<const Pulse>(c.pulses.data(), c.size), x);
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
  for (auto& c : channels_) c.size = 0;
  dropped_ = 0;
}

void FrameSampler::assign_pulses(const FrameSampler& other) noexcept {
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    Channel& c = channels_[ch];
    const Channel& o = other.channels_[ch];
    c.size = std::min(o.size, c.pulses.size());
    dropped_ += o.size - c.size;
    std::copy(o.pulses.begin(), o.pulses.begin() + static_cast<std::ptrdiff_t>(c.size), c.pulses.begin());
  }
}

std::size_t FrameSampler::active() const noexcept {
  std::size_t n = 0;
  for (const auto& c : channels_) n += c.size;
  return n;
}

}  // namespace jali
