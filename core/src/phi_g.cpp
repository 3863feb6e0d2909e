#include "orbitmon/core/phi_g.hpp"

#include <cmath>
#include <numbers>

namespace orbitmon::core {

double fold_axis_angle_deg(double deg) {
  if (!std::isfinite(deg)) return kNaN;
  double f = std::fmod(deg, 180.0);  // (-180, 180)
  if (f <= -90.0) f += 180.0;
  if (f > 90.0) f -= 180.0;
  return f;
}

double phi_g_deg_from_covariance(double cxx, double cxy, double cyy) {
  const double rad = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
  return fold_axis_angle_deg(rad * 180.0 / std::numbers::pi);
}

double phi_g_deg_from_axis(double vx, double vy) {
  if (vx == 0.0 && vy == 0.0) return kNaN;
  return fold_axis_angle_deg(std::atan2(vy, vx) * 180.0 / std::numbers::pi);
}

}  // namespace orbitmon::core
