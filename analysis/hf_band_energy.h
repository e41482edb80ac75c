#pragma once
// Energy of a frequency band in short sub-frames, for the high-frequency intensity.
//
// Praat's reference (corpus README) filters the whole sound with "Filter (pass Hann band)"
// and then measures intensity (Kaiser window, 64 ms). A stream cannot FFT the whole sound,
// so we split it into sub-frames of 2H samples, hop H, under a sine window (whose squares
// sum to 1 at 50 % overlap, so sub-frame energies add up to the signal's energy), take the
// band's energy of each sub-frame from its spectrum (Parseval) with the same Hann-shaped
// band edges, and weight the sub-frame energies by the Kaiser window at their centres.
// The tapers' side lobes fall 12 dB/octave: a 500 Hz tone leaks into the 8-20 kHz band at
// -74 dB (spec < -70 dB, tested; a 50 %-overlapped sine window reaches -80 dB at 1.5x the
// FFT work), far below speech's own high-band level (-20 .. -50 dB re the whole band).
// Allocation in the constructor; energy() is noexcept.
#include <span>
#include <vector>

#include "real_fft.h"
#include "analysis/shared_table.h"

namespace jali::analysis {

class HfBandEnergy {
 public:
  HfBandEnergy() = default;
  // length: N samples (a power of two, the FFT size), taper: T < N/2 samples; hop H = N - T.
  // Band [low_hz, high_hz] with Hann edges of +-smoothing_hz.
  HfBandEnergy(double sample_rate, int length, int taper, double low_hz, double high_hz, double smoothing_hz);

  int hop() const noexcept { return nfft_ - taper_; }
  int taper() const noexcept { return taper_; }
  int length() const noexcept { return nfft_; }
  // Sub-frame j covers samples [j H - T, (j + 1) H); its energy is centred at j H + (H - T) / 2.
  // Sum over the sub-frame of the squared band-limited signal (times the squared window).
  // x: length() samples.
  double energy(std::span<const float> x) noexcept;

  // Swaps the tables for `tables`' equal ones (construction time; values unchanged).
  void share_tables(TableInterner& tables);

 private:
  int nfft_ = 0, taper_ = 0;
  int first_bin_ = 0, last_bin_ = -1;         // the bins with a non-zero band mask
  SharedTable<float> window_, gain_;  // gain_: squared band mask per bin, x Parseval weight
  RealFft fft_;
};

}  // namespace jali::analysis
