#include "polyphase_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace orbitmon::firmware::acquisition {

namespace {

double sinc(double x) {
  if (std::abs(x) < 1e-12) return 1.0;
  const double px = std::numbers::pi * x;
  return std::sin(px) / px;
}

}  // namespace

PolyphaseKernel::PolyphaseKernel(const LowpassSpec& spec) : phases_(spec.phases) {
  const double nyquist = 0.5 * spec.input_rate_hz;
  if (!(spec.passband_hz > 0.0) || !(spec.stopband_hz > spec.passband_hz) ||
      !(spec.stopband_hz < nyquist) || !(spec.stopband_db > 20.0) || spec.phases < 16) {
    throw std::invalid_argument(
        "anti-alias filter: need 0 < passband_hz < stopband_hz < half the chip rate, "
        "stopband_db > 20 and at least 16 phases");
  }
  // Kaiser's design rules: β from the attenuation, length from attenuation and transition.
  const double a = spec.stopband_db;
  beta_ = a > 50.0 ? 0.1102 * (a - 8.7) : 0.5842 * std::pow(a - 21.0, 0.4) + 0.07886 * (a - 21.0);
  const double transition = (spec.stopband_hz - spec.passband_hz) / spec.input_rate_hz;
  const double length = (a - 7.95) / (14.36 * transition) + 1.0;
  half_length_ = static_cast<int>(std::ceil(0.5 * length));
  taps_ = static_cast<std::size_t>(2 * half_length_);
  cutoff_hz_ = 0.5 * (spec.passband_hz + spec.stopband_hz);
  const double fc = cutoff_hz_ / spec.input_rate_hz;  // cycles per input sample

  const double h = static_cast<double>(half_length_);
  const double i0_beta = std::cyl_bessel_i(0.0, beta_);
  table_.resize((phases_ + 1) * taps_);
  for (std::size_t p = 0; p <= phases_; ++p) {
    const double frac = static_cast<double>(p) / static_cast<double>(phases_);
    double* w = &table_[p * taps_];
    double sum = 0.0;
    for (std::size_t m = 0; m < taps_; ++m) {
      // Distance from the output position to input sample i−H+1+m, in samples: |d| ≤ H.
      const double d = frac + h - 1.0 - static_cast<double>(m);
      const double r = std::min(1.0, std::abs(d) / h);
      const double window = std::cyl_bessel_i(0.0, beta_ * std::sqrt(1.0 - r * r)) / i0_beta;
      w[m] = 2.0 * fc * sinc(2.0 * fc * d) * window;
      sum += w[m];
    }
    for (std::size_t m = 0; m < taps_; ++m) w[m] /= sum;  // unit DC gain at every offset
  }
}

}  // namespace orbitmon::firmware::acquisition
