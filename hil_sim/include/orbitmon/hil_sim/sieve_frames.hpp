#pragma once
// The two rotations between the module housing and gravity, in the column-vector convention of
// docs/algorithms.md and core/registration_apply.hpp:
//   m_a = R_a m_c   R_a: housing → machine (assembly, eq. 7)
//   m_f = R_f m_a   R_f: machine → gravity-aligned (field, eq. 8)
// The simulator builds the truth from these; a perfect registration recovers exactly them.

#include <Eigen/Core>

namespace orbitmon::hil_sim {

// How far the machine stands off level, in the small-angle convention of core/inclination.hpp:
// the up direction seen in machine coordinates is T·x̂, T the rotation by the vector
// ω = (0, about_y, about_z). about_z > 0 leans up towards +y (feed), about_y > 0 towards −z.
// There is no component about x: rotation about gravity is not a tilt and no accelerometer can
// see it, so R_f = Tᵀ is exactly the shortest-arc rotation a registration finds.
struct MachineTilt {
  double about_y_deg = 0.0;
  double about_z_deg = 0.0;
};

// T: gravity-aligned → machine coordinates.
[[nodiscard]] Eigen::Matrix3d tilt_rotation(const MachineTilt& tilt) noexcept;
// R_f = Tᵀ: machine → gravity-aligned.
[[nodiscard]] Eigen::Matrix3d field_rotation(const MachineTilt& tilt) noexcept;
// Up (against gravity) in machine coordinates, unit length: T·x̂.
[[nodiscard]] Eigen::Vector3d up_in_machine(const MachineTilt& tilt) noexcept;
// Angle between machine +x and up, degrees (= |ω|).
[[nodiscard]] double total_tilt_deg(const MachineTilt& tilt) noexcept;

// R_a from three angles in degrees, built like the chip rotation R_m (eq. 2-3):
// R_a = Rz(z) Ry(y) Rx(x), mapping housing → machine coordinates.
[[nodiscard]] Eigen::Matrix3d mounting_rotation(const Eigen::Vector3d& angle_deg) noexcept;

}  // namespace orbitmon::hil_sim
