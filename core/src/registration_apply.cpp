#include "orbitmon/core/registration_apply.hpp"

namespace orbitmon::core {

void rotate_samples(const Eigen::Matrix3d& rotation, Samples& samples) {
  for (Eigen::Index k = 0; k < samples.cols(); ++k) {
    const Eigen::Vector3d v = samples.col(k);
    samples.col(k) = rotation * v;
  }
}

}  // namespace orbitmon::core
