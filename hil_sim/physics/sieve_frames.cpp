#include "orbitmon/hil_sim/sieve_frames.hpp"

#include <Eigen/Geometry>
#include <numbers>

namespace orbitmon::hil_sim {

namespace {
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

Eigen::Vector3d tilt_vector_rad(const MachineTilt& tilt) {
  return {0.0, tilt.about_y_deg * kRadPerDeg, tilt.about_z_deg * kRadPerDeg};
}
}  // namespace

Eigen::Matrix3d tilt_rotation(const MachineTilt& tilt) noexcept {
  const Eigen::Vector3d omega = tilt_vector_rad(tilt);
  const double angle = omega.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

Eigen::Matrix3d field_rotation(const MachineTilt& tilt) noexcept {
  return tilt_rotation(tilt).transpose();
}

Eigen::Vector3d up_in_machine(const MachineTilt& tilt) noexcept {
  return tilt_rotation(tilt) * Eigen::Vector3d::UnitX();
}

double total_tilt_deg(const MachineTilt& tilt) noexcept {
  return tilt_vector_rad(tilt).norm() / kRadPerDeg;
}

Eigen::Matrix3d mounting_rotation(const Eigen::Vector3d& angle_deg) noexcept {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const Vector3d a = angle_deg * kRadPerDeg;
  return (AngleAxisd(a.z(), Vector3d::UnitZ()) * AngleAxisd(a.y(), Vector3d::UnitY()) *
          AngleAxisd(a.x(), Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace orbitmon::hil_sim
