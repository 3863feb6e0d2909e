#include "orbitmon/core/fft.hpp"

#include <cmath>
#include <numbers>

namespace orbitmon::core {

RealFft::RealFft(std::size_t max_n) {
  window_.reserve(max_n);
  scratch_.reserve(max_n);
}

void RealFft::ensure_window(std::size_t n) {
  if (n == window_n_) return;
  // Periodic Hann: its DFT has exactly three non-zero bins, which the interpolation relies on.
  window_.resize(n);
  window_sum_ = 0.0;
  window_power_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::sin(std::numbers::pi * static_cast<double>(i) / static_cast<double>(n));
    window_[i] = s * s;
    window_sum_ += window_[i];
    window_power_ += window_[i] * window_[i];
  }
  window_n_ = n;
}

double RealFft::hann_spectrum(const double* x, std::size_t n,
                              std::vector<std::complex<double>>& out) {
  ensure_window(n);
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += x[i];
  mean /= static_cast<double>(n);
  scratch_.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch_[i] = (x[i] - mean) * window_[i];
  out.resize(n / 2 + 1);
  // Eigen's half-spectrum mode writes bins 0..n/2 only.
  fft_.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft_.fwd(out.data(), scratch_.data(), static_cast<Eigen::Index>(n));
  return window_sum_;
}

void RealFft::spectrum(const double* x, std::size_t n, std::vector<std::complex<double>>& out) {
  out.resize(n / 2 + 1);
  fft_.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft_.fwd(out.data(), x, static_cast<Eigen::Index>(n));
}

double RealFft::window_power_sum(std::size_t n) const {
  return n == window_n_ ? window_power_ : std::nan("");
}

InterpolatedPeak interpolate_hann_peak(double mag_left, double mag_peak, double mag_right,
                                       std::size_t k, double window_sum) {
  // For the Hann window, |W(δ)| ∝ sinc(δ) / (1 - δ²); the ratio of the larger neighbour to the
  // peak, α, gives δ = (2α - 1) / (α + 1) exactly for a lone sinusoid.
  double delta = 0.0;
  if (mag_peak > 0.0) {
    if (mag_right >= mag_left) {
      const double alpha = mag_right / mag_peak;
      delta = (2.0 * alpha - 1.0) / (alpha + 1.0);
    } else {
      const double alpha = mag_left / mag_peak;
      delta = -(2.0 * alpha - 1.0) / (alpha + 1.0);
    }
  }
  if (delta > 0.5) delta = 0.5;
  if (delta < -0.5) delta = -0.5;
  double gain = 1.0;  // |W(δ)| / |W(0)|
  if (std::abs(delta) > 1e-12) {
    const double pd = std::numbers::pi * delta;
    gain = std::sin(pd) / pd / (1.0 - delta * delta);
  }
  InterpolatedPeak p;
  p.bin = static_cast<double>(k) + delta;
  p.amplitude = 2.0 * mag_peak / (window_sum * gain);
  return p;
}

}  // namespace orbitmon::core
