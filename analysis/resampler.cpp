#include "analysis/resampler.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "analysis/kaiser.h"

namespace jali {

namespace {

constexpr int kTableSteps = 512;  // kernel samples per input sample (linear interpolation between)
// Zero crossings of the low-pass kernel on each side, counted at the lower of the two rates, and
// the Kaiser β: 16 crossings with β = 8 give a stop band below about -75 dB, far more than the
// recognizer's 16-bit integer input and MFCC front end can tell apart.
constexpr int kZeroCrossings = 16;
constexpr double kKaiserBeta = 8.0;
// Pass band edge as a fraction of the lower Nyquist frequency: 0.9 of 8 kHz = 7.2 kHz, above the
// model's highest mel filter (6.8 kHz, -upperf in the en-us feat.params).
constexpr double kPassFraction = 0.9;

}  // namespace

StreamingResampler::StreamingResampler(int input_rate, int output_rate)
    : in_rate_(input_rate), out_rate_(output_rate), passthrough_(input_rate == output_rate) {
  if (input_rate < 8000 || input_rate > 384000 || output_rate < 8000 || output_rate > 384000)
    throw std::invalid_argument("resampler: rates must be 8000..384000 Hz, got " +
                                std::to_string(input_rate) + " -> " + std::to_string(output_rate));
  if (passthrough_) return;
  cutoff_ = kPassFraction * std::min(1.0, static_cast<double>(output_rate) / input_rate);
  half_ = static_cast<int>(std::ceil(kZeroCrossings / cutoff_));
  table_.resize(static_cast<std::size_t>(half_) * kTableSteps + 2);
  const double i0_beta = analysis::bessel_i0(kKaiserBeta);
  for (std::size_t i = 0; i < table_.size(); ++i) {
    const double u = static_cast<double>(i) / kTableSteps;
    const double r = u / half_;
    if (r >= 1.0) {
      table_[i] = 0.0f;
      continue;
    }
    const double arg = std::numbers::pi * cutoff_ * u;
    const double sinc = u == 0.0 ? 1.0 : std::sin(arg) / arg;
    const double window = analysis::bessel_i0(kKaiserBeta * std::sqrt(1.0 - r * r)) / i0_beta;
    table_[i] = static_cast<float>(cutoff_ * sinc * window);
  }
}

double StreamingResampler::kernel(double u) const noexcept {
  const double a = std::abs(u) * kTableSteps;
  const auto i = static_cast<std::size_t>(a);
  if (i + 1 >= table_.size()) return 0.0;
  const double f = a - static_cast<double>(i);
  return table_[i] + f * (table_[i + 1] - table_[i]);
}

float StreamingResampler::output_at(std::uint64_t j) const noexcept {
  // Position of output j in input samples: x = j·in/out = k0 + frac, exact in integers.
  const std::uint64_t num = j * static_cast<std::uint64_t>(in_rate_);
  const auto k0 = static_cast<std::int64_t>(num / static_cast<std::uint64_t>(out_rate_));
  const double frac = static_cast<double>(num % static_cast<std::uint64_t>(out_rate_)) / out_rate_;
  const std::int64_t first = std::max<std::int64_t>(k0 - half_ + 1, static_cast<std::int64_t>(base_));
  const std::int64_t last = std::min<std::int64_t>(
      k0 + half_, static_cast<std::int64_t>(base_ + history_.size()) - 1);
  double acc = 0.0;
  for (std::int64_t k = first; k <= last; ++k)
    acc += history_[static_cast<std::size_t>(k - static_cast<std::int64_t>(base_))] *
           kernel(static_cast<double>(k0 - k) + frac);
  return static_cast<float>(acc);
}

void StreamingResampler::compact() {
  // Keep the inputs the next output still needs: from k0(next_out_) - half_ + 1 on.
  const std::uint64_t num = next_out_ * static_cast<std::uint64_t>(in_rate_);
  const auto k0 = static_cast<std::int64_t>(num / static_cast<std::uint64_t>(out_rate_));
  const std::int64_t keep_from = k0 - half_ + 1;
  if (keep_from <= static_cast<std::int64_t>(base_)) return;
  const auto drop = std::min<std::size_t>(static_cast<std::size_t>(keep_from - static_cast<std::int64_t>(base_)),
                                          history_.size());
  history_.erase(history_.begin(), history_.begin() + static_cast<std::ptrdiff_t>(drop));
  base_ += drop;
}

void StreamingResampler::process(std::span<const float> input, std::vector<float>& out) {
  if (passthrough_) {
    for (float s : input) {
      if (!std::isfinite(s)) {
        ++nonfinite_;
        s = 0.0f;
      }
      out.push_back(s);
    }
    total_in_ += input.size();
    next_out_ += input.size();
    return;
  }
  for (float s : input) {
    if (!std::isfinite(s)) {
      ++nonfinite_;
      s = 0.0f;
    }
    history_.push_back(s);
  }
  total_in_ += input.size();
  // Output j is computable once input index k0(j) + half_ has arrived.
  for (;;) {
    const std::uint64_t num = next_out_ * static_cast<std::uint64_t>(in_rate_);
    const std::uint64_t k0 = num / static_cast<std::uint64_t>(out_rate_);
    if (k0 + static_cast<std::uint64_t>(half_) >= total_in_) break;
    out.push_back(output_at(next_out_));
    ++next_out_;
  }
  compact();
}

void StreamingResampler::finish(std::vector<float>& out) {
  // Outputs whose time lies inside the input: j·in/out < total_in.
  const std::uint64_t end = (total_in_ * static_cast<std::uint64_t>(out_rate_) +
                             static_cast<std::uint64_t>(in_rate_) / 2) /
                            static_cast<std::uint64_t>(in_rate_);
  if (passthrough_) return;
  while (next_out_ < end) {
    out.push_back(output_at(next_out_));
    ++next_out_;
  }
  compact();
}

std::vector<float> resample_clip(std::span<const float> in, int in_rate, int out_rate) {
  if (in_rate == out_rate) return {in.begin(), in.end()};
  StreamingResampler resampler(in_rate, out_rate);
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(static_cast<double>(in.size()) * out_rate / in_rate) + 2);
  resampler.process(in, out);
  resampler.finish(out);
  return out;
}

}  // namespace jali
