#pragma once
// Whole-clip sample-rate conversion for playback: espeak-ng writes 22050 Hz and a JACK server
// runs at its own rate (48 kHz in the tests), which neither PortAudio nor RtAudio convert.
// Windowed-sinc interpolation (Blackman window, 16 zero crossings each side of the centre at
// the lower of the two rates' Nyquist frequencies, cutoff 0.95 of it), evaluated directly per
// output sample: the clip is known before it plays, so the cost (≈ 32 taps per output sample,
// a few ms per second of speech) is paid once, off any real-time thread. No Debian package with
// headers for this is installed (libsamplerate has only its runtime), hence this small one.
#include <span>
#include <vector>

namespace jali {

// Returns `in` (at in_rate Hz) converted to out_rate Hz; length round(in.size() * out/in).
// Rates must be positive; equal rates copy. Allocates; not for real-time threads.
std::vector<float> resample_clip(std::span<const float> in, int in_rate, int out_rate);

}  // namespace jali
