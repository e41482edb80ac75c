#pragma once
// Sample-rate conversion: the one resampler. Streaming (StreamingResampler) for the recognizer's
// 16 kHz (the rate the shipped en-us acoustic model was trained at; its feature front end
// assumes it), and whole clips (resample_clip) for playback at a device's rate and for the
// bench's material. Windowed-sinc interpolation with a Kaiser window (16 zero crossings a side
// at the lower rate, beta 8, cutoff at 0.9 of the lower Nyquist frequency), evaluated from a
// precomputed kernel table.
//
// Time contract: output sample j is the band-limited input signal at input media time
// j / output_rate exactly (no group delay to compensate), so recognizer frame times map back to
// the caller's media time without a correction. The cost is look-ahead: output j is produced
// only once input up to j·in/out + half_width() samples has arrived (≈ 1 ms at 16 kHz).
//
// Why ours and not libsamplerate (0.2.2, Debian), measured against it: 30 s of noise and single
// tones in 256-sample blocks, 48->16, 44.1->16, 22.05->16, 22.05->48 and 48->44.1 kHz; speeds
// best of 3 on a shared 2-core VM:
//   * speed: 89-375x real time, against 64-182x for its medium converter (21-48x for the best,
//     129-562x for the fastest, whose error is already -11 dB at 0.8 of the Nyquist frequency);
//   * accuracy: less than its medium converter's, enough for what it feeds. Error against the
//     exact signal, relative to a 0.3 tone: -82 to -99 dB up to 0.75 of the lower Nyquist
//     frequency (6 kHz at 16 kHz; the 16-bit samples the recognizer takes are at -88 dB; medium
//     -111 to -134 dB), -35 dB at 0.8, -16 dB at 0.85 (the roll-off); aliases -84 to -95 dB
//     (medium -117 to -129 dB);
//   * look-ahead: 0.4-1.1 ms (half_width()), against 1.1-2.9 ms (medium), 3.3-9 ms (best);
//   * the stream's end: exactly round(n · out/in) samples, each at its exact time; its streaming
//     interface returned up to 313 samples fewer (6.5 ms of the end lost);
//   * the recognizer's transcripts and alignments stay as they were measured (docs/recognition.md).
//
// Thread: one owner. Not real-time: process() may grow its history buffer. Non-finite input
// samples are replaced by 0 and counted.
#include <cstdint>
#include <span>
#include <vector>

namespace jali {

class StreamingResampler {
 public:
  // input_rate, output_rate in Hz, 8000..384000. Throws std::invalid_argument otherwise.
  StreamingResampler(int input_rate, int output_rate);

  // Appends the next input samples and writes every output sample that is now computable to
  // `out` (appended; `out` is not cleared).
  void process(std::span<const float> input, std::vector<float>& out);
  // End of input: the signal is taken as zero after the last sample; writes the remaining
  // outputs up to the input's end time (round(total_in · out / in) outputs in all).
  void finish(std::vector<float>& out);

  int input_rate() const noexcept { return in_rate_; }
  int output_rate() const noexcept { return out_rate_; }
  std::uint64_t input_samples() const noexcept { return total_in_; }
  std::uint64_t output_samples() const noexcept { return next_out_; }
  std::uint64_t nonfinite_samples() const noexcept { return nonfinite_; }
  // Kernel half width in input samples (the look-ahead).
  int half_width() const noexcept { return half_; }

 private:
  double kernel(double u) const noexcept;  // u in input samples, |u| < half_
  float output_at(std::uint64_t j) const noexcept;
  void compact();

  int in_rate_;
  int out_rate_;
  bool passthrough_;
  int half_ = 0;                 // kernel support is (-half_, half_) input samples
  double cutoff_ = 1.0;          // cutoff as a fraction of the input Nyquist frequency
  std::vector<float> table_;     // kernel(u) sampled at u = i / kTableSteps, u in [0, half_]
  std::vector<float> history_;   // input samples [base_, base_ + history_.size())
  std::uint64_t base_ = 0;
  std::uint64_t total_in_ = 0;
  std::uint64_t next_out_ = 0;
  std::uint64_t nonfinite_ = 0;
};

// `in` (at in_rate Hz) converted to out_rate Hz, round(in.size() · out/in) samples, as a
// StreamingResampler fed the whole clip and finished. Equal rates copy. Rates 8000..384000 Hz
// (std::invalid_argument otherwise). Allocates; not for real-time threads.
std::vector<float> resample_clip(std::span<const float> in, int in_rate, int out_rate);

}  // namespace jali
