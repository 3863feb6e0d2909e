#include "resampler.hpp"

#include <cstddef>

namespace orbitmon::firmware::acquisition {

bool Resampler::can_evaluate(const SampleHistory& history, const SamplePosition& x) const noexcept {
  const std::int64_t first = x.index - kernel_.half_length() + 1;
  const std::int64_t last = x.index + kernel_.half_length();
  return first >= history.begin() && last < history.end();
}

std::array<double, 3> Resampler::evaluate(const SampleHistory& history,
                                          const SamplePosition& x) const noexcept {
  // Weights for offset x.frac, interpolated between the two nearest table rows.
  const double phase = x.frac * static_cast<double>(kernel_.phases());
  std::size_t p = static_cast<std::size_t>(phase);
  if (p >= kernel_.phases()) p = kernel_.phases() - 1;  // frac rounding up to 1.0
  const double mu = phase - static_cast<double>(p);
  const double* w0 = kernel_.row(p);
  const double* w1 = kernel_.row(p + 1);
  const std::int64_t first = x.index - kernel_.half_length() + 1;
  const double* in_x = history.window(0, first);
  const double* in_y = history.window(1, first);
  const double* in_z = history.window(2, first);
  double ax = 0.0, ay = 0.0, az = 0.0;
  const std::size_t taps = kernel_.taps();
  for (std::size_t m = 0; m < taps; ++m) {
    const double w = w0[m] + mu * (w1[m] - w0[m]);
    ax += w * in_x[m];
    ay += w * in_y[m];
    az += w * in_z[m];
  }
  return {ax, ay, az};
}

}  // namespace orbitmon::firmware::acquisition
