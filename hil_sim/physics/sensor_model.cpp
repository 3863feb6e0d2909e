#include "orbitmon/hil_sim/sensor_model.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

namespace orbitmon::hil_sim {

double noise_sigma_from_density(double density_ug_rtHz, double bandwidth_hz) {
  if (!(density_ug_rtHz >= 0.0) || !(bandwidth_hz > 0.0)) {
    throw std::invalid_argument("noise density must be >= 0 and bandwidth > 0");
  }
  return density_ug_rtHz * 1e-6 * kStandardGravity_m_s2 * std::sqrt(bandwidth_hz);
}

SensorModel::SensorModel(const SensorParams& params)
    : params_(params), affine_(core::to_affine(params.calibration)) {
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(affine_.matrix);
  if (!lu.isInvertible()) throw std::invalid_argument("sensor gains must be non-zero");
  inverse_ = lu.inverse();
}

Eigen::Vector3d SensorModel::offset_shift_m_s2(double temperature_c) const noexcept {
  return params_.offset_drift_mg_per_c * (kMg_m_s2 * (temperature_c - kReferenceTemperatureC));
}

Eigen::Vector3d SensorModel::chip_reading(const Eigen::Vector3d& housing_m_s2,
                                          double temperature_c) const noexcept {
  return inverse_ * (housing_m_s2 - affine_.offset) + offset_shift_m_s2(temperature_c);
}

}  // namespace orbitmon::hil_sim
