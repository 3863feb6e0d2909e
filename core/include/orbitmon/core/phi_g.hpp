#pragma once
// Orientation of the orbit's major axis against gravity, eq. (27)-(28): measured from +x (up)
// towards +y (feed), folded into (-90°, +90°]. Sign-invariant by construction.

#include <Eigen/Core>

#include "orbitmon/core/frame.hpp"

namespace orbitmon::core {

// From the x-y covariance of the mean-free, trimmed data: φ = ½·atan2(2 Cxy, Cxx − Cyy). This is
// the angle of the major eigenvector of [[Cxx, Cxy], [Cxy, Cyy]] and has no sign to flip.
[[nodiscard]] double phi_g_deg_from_covariance(double cxx, double cxy, double cyy);

// From a principal direction (x, y components): v and −v give the same angle.
[[nodiscard]] double phi_g_deg_from_axis(double vx, double vy);

// Folds any angle in degrees into (-90, 90].
[[nodiscard]] double fold_axis_angle_deg(double deg);

}  // namespace orbitmon::core
