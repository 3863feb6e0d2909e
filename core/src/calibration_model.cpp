#include "orbitmon/core/calibration_model.hpp"

#include <Eigen/Geometry>

namespace orbitmon::core {

Eigen::Matrix3d chip_rotation(const Eigen::Vector3d& angle_rad) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(angle_rad.z(), Vector3d::UnitZ()) *
          AngleAxisd(angle_rad.y(), Vector3d::UnitY()) *
          AngleAxisd(angle_rad.x(), Vector3d::UnitX()))
      .toRotationMatrix();
}

AffineMap to_affine(const CalibrationParams& p) {
  AffineMap m;
  m.matrix = p.gain.asDiagonal() * chip_rotation(p.angle_rad);
  m.offset = p.offset;
  return m;
}

Eigen::Vector3d apply_calibration(const AffineMap& map, const Eigen::Vector3d& raw) {
  return map.matrix * raw + map.offset;
}

void apply_calibration(const AffineMap& map, Samples& samples) {
  for (Eigen::Index k = 0; k < samples.cols(); ++k) {
    const Eigen::Vector3d v = samples.col(k);
    samples.col(k) = map.matrix * v + map.offset;
  }
}

Eigen::Vector3d invert_calibration(const AffineMap& map, const Eigen::Vector3d& calibrated) {
  return map.matrix.partialPivLu().solve(calibrated - map.offset);
}

}  // namespace orbitmon::core
