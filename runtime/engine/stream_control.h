#pragma once
// A live control for one stream (docs/engine.md, "Live controls"): JA/LI overrides and their
// release, a look-ahead change, mute. Any thread may send one (StreamInput::push_control); the
// stream's worker applies it between two frames.
#include <cstdint>

namespace jali::engine {

enum class StreamControlKind : std::uint8_t { JawOverride, LipOverride, Latency, Mute };

struct StreamControl {
  StreamControlKind kind = StreamControlKind::JawOverride;
  // JawOverride / LipOverride: the override 0..1 (ignored when release). Latency: seconds,
  // 0..10. Mute: 1 muted, 0 not.
  float value = 0.0f;
  bool release = false;  // JawOverride / LipOverride: back to the audio-driven value

  static StreamControl jaw(float v) noexcept { return {StreamControlKind::JawOverride, v, false}; }
  static StreamControl jaw_release() noexcept { return {StreamControlKind::JawOverride, 0.0f, true}; }
  static StreamControl lip(float v) noexcept { return {StreamControlKind::LipOverride, v, false}; }
  static StreamControl lip_release() noexcept { return {StreamControlKind::LipOverride, 0.0f, true}; }
  static StreamControl latency(double seconds) noexcept {
    return {StreamControlKind::Latency, static_cast<float>(seconds), false};
  }
  static StreamControl mute(bool on) noexcept { return {StreamControlKind::Mute, on ? 1.0f : 0.0f, false}; }
};

}  // namespace jali::engine
