#include "orbitmon/core/inclination.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "orbitmon/core/registration_fit.hpp"

namespace orbitmon::core {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
}

Tilt measure_tilt(const Eigen::Vector3d& dc, const Eigen::Vector3d& dc_std_of_mean,
                  const Eigen::Vector3d& reference_up, const InclinationConfig& c) {
  Tilt t;
  if (!dc.allFinite() || !reference_up.allFinite() || !(reference_up.norm() > 0.0) ||
      !(dc.norm() > 0.0)) {
    return t;
  }
  // Express the DC vector in a frame where the reference is +x.
  const Eigen::Vector3d g = shortest_arc_to_up(reference_up) * dc;
  const double mag = g.norm();
  t.total_deg = std::acos(std::clamp(g.x() / mag, -1.0, 1.0)) * kDeg;
  t.about_z_deg = std::atan2(g.y(), g.x()) * kDeg;
  t.about_y_deg = std::atan2(-g.z(), g.x()) * kDeg;
  // Component σ: the perpendicular noise over |g| (the components are rotations of the reference
  // frame, so the largest per-axis σ bounds them whatever the rotation).
  const double sigma = dc_std_of_mean.allFinite() ? dc_std_of_mean.maxCoeff() : kNaN;
  t.std_deg = sigma / mag * kDeg;
  t.reliable = std::isfinite(t.std_deg) && t.std_deg <= c.max_uncertainty_deg &&
               std::abs(mag - c.g_local_m_s2) <= c.magnitude_tolerance_m_s2;
  return t;
}

bool InclinationMonitor::Level::step(double tilt_deg, double threshold, double hysteresis,
                                     std::uint32_t n) {
  const bool wants_change = active ? tilt_deg < threshold - hysteresis : tilt_deg >= threshold;
  pending = wants_change ? pending + 1 : 0;
  if (pending >= std::max<std::uint32_t>(n, 1)) {
    active = !active;
    pending = 0;
  }
  return active;
}

const InclinationState& InclinationMonitor::update(const Tilt& tilt) {
  state_.unreliable = !tilt.reliable;
  if (!tilt.reliable) {
    // No decision on a frame we cannot judge, and it breaks any run of consecutive frames.
    warning_.pending = 0;
    alarm_.pending = 0;
    return state_;
  }
  const std::uint32_t n = config_.debounce_frames;
  state_.warning = warning_.step(tilt.total_deg, config_.warning_deg, config_.hysteresis_deg, n);
  state_.alarm = alarm_.step(tilt.total_deg, config_.alarm_deg, config_.hysteresis_deg, n);
  if (state_.alarm) state_.latched = true;
  return state_;
}

void InclinationMonitor::reset_latch() {
  state_.latched = state_.alarm;
}

}  // namespace orbitmon::core
