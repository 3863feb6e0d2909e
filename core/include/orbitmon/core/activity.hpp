#pragma once
// Activity check, eq. (9): is the machine oscillating, or dormant?

#include <Eigen/Core>

#include "orbitmon/core/frame.hpp"

namespace orbitmon::core {

struct Activity {
  bool running = false;
  double ratio = kNaN;  // max(σx/σz, σy/σz)
  Eigen::Vector3d mean = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d std_dev = Eigen::Vector3d::Constant(kNaN);
};

// r_R > 0. A frame with σz = 0 (a perfectly quiet or stuck z axis) counts as running only if
// x or y moves at all; the ratio is then +inf.
[[nodiscard]] Activity check_activity(const Samples& samples, double ratio_rR);

}  // namespace orbitmon::core
