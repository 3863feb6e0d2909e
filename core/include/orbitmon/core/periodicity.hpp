#pragma once
// Periodicity trimming (the paper's Fig. 9): keep the largest whole number of periods of the
// fitted frequency, so the mean is the DC part and the histogram and ellipse see each phase
// equally often.

#include <Eigen/Core>

namespace orbitmon::core {

struct Trim {
  Eigen::Index samples = 0;  // first `samples` samples of the frame
  double periods = 0.0;      // whole periods they span (≥ 1 when valid)
  bool valid = false;
};

// n samples at fs; freq_hz > 0. Fewer than one whole period: invalid, keep all samples.
[[nodiscard]] Trim trim_to_whole_periods(Eigen::Index n, double sample_rate_hz, double freq_hz);

}  // namespace orbitmon::core
