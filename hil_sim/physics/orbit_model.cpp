#include "orbitmon/hil_sim/orbit_model.hpp"

#include <cmath>
#include <numbers>

namespace orbitmon::hil_sim {

Eigen::Vector3d orbit_major_axis(double phi_g_deg) noexcept {
  const double phi = phi_g_deg * std::numbers::pi / 180.0;
  return {std::cos(phi), std::sin(phi), 0.0};
}

Eigen::Vector3d orbit_minor_axis(double phi_g_deg) noexcept {
  const double phi = phi_g_deg * std::numbers::pi / 180.0;
  return {-std::sin(phi), std::cos(phi), 0.0};
}

Eigen::Vector3d orbit_acceleration(const OrbitShape& shape, std::span<const Harmonic> harmonics,
                                   double theta_rad) noexcept {
  double along_major = std::cos(theta_rad);
  double along_minor = std::sin(theta_rad);
  for (const Harmonic& h : harmonics) {
    const double theta_k = static_cast<double>(h.order) * theta_rad + h.phase_rad;
    along_major += h.relative_amplitude * std::cos(theta_k);
    along_minor += h.relative_amplitude * std::sin(theta_k);
  }
  return shape.semi_major_m_s2 * along_major * orbit_major_axis(shape.phi_g_deg) +
         shape.semi_minor_m_s2 * along_minor * orbit_minor_axis(shape.phi_g_deg);
}

}  // namespace orbitmon::hil_sim
