#pragma once
// The paper's 9-parameter calibration model, eq. (1)-(4): m_c = G R_m m + c.

#include <Eigen/Core>

#include "orbitmon/core/frame.hpp"

namespace orbitmon::core {

struct CalibrationParams {
  Eigen::Vector3d gain = Eigen::Vector3d::Ones();       // g_x, g_y, g_z (dimensionless)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();     // c_x, c_y, c_z in m/s²
  Eigen::Vector3d angle_rad = Eigen::Vector3d::Zero();  // phi_x, phi_y, phi_z
};

// R_m = Rz(phi_z) Ry(phi_y) Rx(phi_x), eq. (2)-(3).
[[nodiscard]] Eigen::Matrix3d chip_rotation(const Eigen::Vector3d& angle_rad);

// The affine map as one matrix and offset: m_c = A m + c with A = G R_m.
struct AffineMap {
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

[[nodiscard]] AffineMap to_affine(const CalibrationParams& p);

// Forward model on one sample and in place on a whole frame (no allocation).
[[nodiscard]] Eigen::Vector3d apply_calibration(const AffineMap& map, const Eigen::Vector3d& raw);
void apply_calibration(const AffineMap& map, Samples& samples);

// Inverse model m = (G R_m)^-1 (m_c - c): the simulator and the tests use it to make raw data.
[[nodiscard]] Eigen::Vector3d invert_calibration(const AffineMap& map,
                                                 const Eigen::Vector3d& calibrated);

}  // namespace orbitmon::core
