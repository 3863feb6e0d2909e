#include "orbitmon/hil_sim/sieve_instant.hpp"

namespace orbitmon::hil_sim {

Eigen::Vector3d machine_specific_force(const SieveInstant& s) noexcept {
  // At rest an accelerometer reads +g along up; up in machine coordinates is R_fᵀ x̂.
  const Eigen::Vector3d gravity =
      s.field_rotation.transpose() * Eigen::Vector3d(s.gravity_m_s2, 0.0, 0.0);
  return gravity + orbit_acceleration(s.orbit, s.harmonics, s.theta_rad) + s.impact_m_s2;
}

Eigen::Vector3d housing_specific_force(const SieveInstant& s) noexcept {
  return s.mounting_rotation.transpose() * machine_specific_force(s);
}

Eigen::Vector3d chip_sample(const SieveInstant& s, const SensorModel& sensor,
                            const WhiteNoise& noise, std::int64_t t_ns) noexcept {
  Eigen::Vector3d machine = machine_specific_force(s);
  if (s.vibration_noise_m_s2 > 0.0) {
    machine += s.vibration_noise_m_s2 * noise.normal3(kVibrationNoiseStream, t_ns);
  }
  const Eigen::Vector3d chip =
      sensor.chip_reading(s.mounting_rotation.transpose() * machine, s.temperature_c);
  return chip +
         sensor.params().noise_sigma_m_s2.cwiseProduct(noise.normal3(kSensorNoiseStream, t_ns));
}

}  // namespace orbitmon::hil_sim
