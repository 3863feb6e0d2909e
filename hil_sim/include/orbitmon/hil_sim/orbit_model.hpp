#pragma once
// The sieve's orbit as an acceleration in the machine frame (DESIGN.md §3): an ellipse in the
// machine x-y plane, plus optional harmonics of the same shape. Conventions follow
// orbit_signal.hpp: a(θ) = A1 cos θ · u + A2 sin θ · v with u the major axis at phi_g from +x
// (up) towards +y (feed) and v = ẑ × u, so the minor-axis motion is a quarter period behind.

#include <Eigen/Core>
#include <span>

namespace orbitmon::hil_sim {

// Harmonic k of the orbit: the same ellipse at k times the frequency, scaled by
// relative_amplitude, at phase k·θ + phase_rad. Exciters, bearings and loose mounts make them.
struct Harmonic {
  int order = 2;
  double relative_amplitude = 0.0;  // of the fundamental's semi-axes
  double phase_rad = 0.0;
};

struct OrbitShape {
  double semi_major_m_s2 = 0.0;  // A1, acceleration amplitude along the major axis
  double semi_minor_m_s2 = 0.0;  // A2, along the minor axis
  double phi_g_deg = 0.0;        // major axis in the machine x-y plane, from +x towards +y
};

// Unit major axis u and minor axis v = ẑ × u in machine coordinates.
[[nodiscard]] Eigen::Vector3d orbit_major_axis(double phi_g_deg) noexcept;
[[nodiscard]] Eigen::Vector3d orbit_minor_axis(double phi_g_deg) noexcept;

// Acceleration of the deck (machine frame, m/s²) at orbit phase angle theta_rad.
[[nodiscard]] Eigen::Vector3d orbit_acceleration(const OrbitShape& shape,
                                                 std::span<const Harmonic> harmonics,
                                                 double theta_rad) noexcept;

}  // namespace orbitmon::hil_sim
