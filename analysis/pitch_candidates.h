#pragma once
// Pitch candidates of one frame by Boersma's (1993) autocorrelation method, as Praat's
// "To Pitch (ac)" computes them (fon/Sound_to_Pitch.cpp, Sound_into_PitchFrame, method
// AC_HANNING): local mean removed, Hanning window, autocorrelation by FFT normalised by
// the window's own autocorrelation (Boersma 1993 eq. 9), maxima above half the voicing
// threshold as candidates, strengths by sinc interpolation and refined by Brent's method.
// Allocation at construction only; analyse() is noexcept and touches preallocated buffers.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "real_fft.h"
#include "analysis/shared_table.h"

namespace jali::analysis {

inline constexpr int kMaxPitchCandidates = 16;

struct PitchCandidates {
  int count = 1;  // candidate 0 is always "unvoiced" (frequency 0)
  std::array<double, kMaxPitchCandidates> frequency{};
  std::array<double, kMaxPitchCandidates> strength{};
  std::array<int, kMaxPitchCandidates> lag{};  // integer lag of each maximum (for refine())
  bool refined = false;                         // second pass (sinc maximisation) done
  double local_peak = 0.0;  // max |windowed frame| within half a longest period of the centre
  double raw_peak = 0.0;    // the same without the window: feeds the running global peak
};

class PitchCandidateAnalyzer {
 public:
  PitchCandidateAnalyzer() = default;
  // rate_hz: sample rate of the (decimated) pitch signal.
  PitchCandidateAnalyzer(double rate_hz, double floor_hz, double ceiling_hz, int max_candidates,
                         double voicing_threshold, double octave_cost);

  // The frame centred at t (seconds) needs the samples [first_sample(t), first_sample(t) + span()).
  std::int64_t first_sample(double t) const noexcept;
  int span() const noexcept { return 2 * extent_; }
  // Samples outside the sound must be zeros. Returns the candidates of this frame.
  // refine_all: run Praat's second pass (Brent maximisation of the sinc-interpolated
  // autocorrelation) on every candidate, as Praat does; otherwise candidates keep their
  // first-pass estimates (parabolic lag, sinc-30 strength) and the caller refines only
  // the candidate the path chose with refine(), using the frame's autocorrelation().
  void analyse(std::span<const float> samples, PitchCandidates& out, bool refine_all) noexcept {
    analyse(samples, out, refine_all, r_);
  }
  // The same, with the frame's normalised autocorrelation written to r (autocorrelation_size()
  // values) instead of autocorrelation(): a caller that keeps it for refine() writes it once.
  // May be left unwritten for a frame that ends with a single candidate (e.g. silence).
  void analyse(std::span<const float> samples, PitchCandidates& out, bool refine_all, std::span<double> r) noexcept;
  // The normalised autocorrelation of the last frame analysed without an r of the caller's,
  // lags -B..B (index lag + B).
  std::span<const double> autocorrelation() const noexcept { return r_; }
  std::size_t autocorrelation_size() const noexcept { return r_.size(); }
  int autocorrelation_lags() const noexcept { return brent_ixmax_; }
  // Second pass for candidate i of `c`, given that frame's autocorrelation r.
  void refine(std::span<const double> r, PitchCandidates& c, int i) const noexcept;

  double ceiling_hz() const noexcept { return ceiling_; }
  double window_seconds() const noexcept { return nsamp_window_ / rate_; }

  // Swaps the tables for `tables`' equal ones (construction time; values unchanged).
  void share_tables(TableInterner& tables);

 private:
  double rate_ = 0.0, dx_ = 0.0, floor_ = 0.0, ceiling_ = 0.0;
  int max_candidates_ = 15;
  double voicing_threshold_ = 0.45, octave_cost_ = 0.01;
  int nsamp_period_ = 0, halfnsamp_period_ = 0;
  int nsamp_window_ = 0, halfnsamp_window_ = 0;
  int maximum_lag_ = 0, brent_ixmax_ = 0, nfft_ = 0, extent_ = 0;
  SharedTable<float> window_;            // Hanning, nsamp_window_
  SharedTable<double> inverse_window_r_; // 1 / normalised autocorrelation of the window, lags 0..nsamp_window
  std::vector<double> r_;        // lags -brent_ixmax .. +brent_ixmax, index lag + brent_ixmax
  RealFft fft_;
};

}  // namespace jali::analysis
