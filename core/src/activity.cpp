#include "orbitmon/core/activity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace orbitmon::core {

Activity check_activity(const Samples& samples, double ratio_rR) {
  Activity a;
  const Eigen::Index n = samples.cols();
  if (n < 2) return a;
  a.mean = samples.rowwise().mean();
  for (int i = 0; i < kAxes; ++i) {
    const double ss = (samples.row(i).array() - a.mean[i]).square().sum();
    a.std_dev[i] = std::sqrt(ss / static_cast<double>(n - 1));
  }
  const double sx = a.std_dev.x();
  const double sy = a.std_dev.y();
  const double sz = a.std_dev.z();
  if (sz > 0.0) {
    a.ratio = std::max(sx / sz, sy / sz);
  } else {
    a.ratio = (sx > 0.0 || sy > 0.0) ? std::numeric_limits<double>::infinity() : 0.0;
  }
  a.running = a.ratio > ratio_rR;
  return a;
}

}  // namespace orbitmon::core
