#pragma once
// Applying the registration rotations R_a (eq. 7, 23) and R_f (eq. 8, 24) to data.
// Convention (column vectors): m_a = R_a m_c, m_f = R_f m_a. The paper's row form
// M_a = M R_a (eq. 23) is the same map with the transposed matrix; we keep one form.

#include <Eigen/Core>

#include "orbitmon/core/frame.hpp"

namespace orbitmon::core {

struct Registration {
  Eigen::Matrix3d assembly = Eigen::Matrix3d::Identity();  // R_a: housing -> machine
  Eigen::Matrix3d field = Eigen::Matrix3d::Identity();     // R_f: machine -> gravity-aligned

  [[nodiscard]] Eigen::Matrix3d combined() const { return field * assembly; }
};

// In place, no allocation: every sample (column) becomes rotation * sample.
void rotate_samples(const Eigen::Matrix3d& rotation, Samples& samples);

}  // namespace orbitmon::core
