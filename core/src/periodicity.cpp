#include "orbitmon/core/periodicity.hpp"

#include <cmath>

namespace orbitmon::core {

Trim trim_to_whole_periods(Eigen::Index n, double sample_rate_hz, double freq_hz) {
  Trim t;
  t.samples = n;
  if (!(freq_hz > 0.0) || !(sample_rate_hz > 0.0) || n <= 0) return t;
  const double samples_per_period = sample_rate_hz / freq_hz;
  const double periods = std::floor(static_cast<double>(n) / samples_per_period);
  if (periods < 1.0) return t;
  // Rounding to the nearest sample leaves at most ½ sample of phase error per frame.
  const auto kept = static_cast<Eigen::Index>(std::llround(periods * samples_per_period));
  t.samples = kept > n ? n : kept;
  t.periods = periods;
  t.valid = true;
  return t;
}

}  // namespace orbitmon::core
