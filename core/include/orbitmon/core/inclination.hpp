#pragma once
// Inclination monitoring, paper §6.5: the tilt of each frame's DC vector against the
// field-registered reference, and a small pure alarm state machine on top of it.

#include <cstdint>

#include <Eigen/Core>

#include "orbitmon/core/frame.hpp"

namespace orbitmon::core {

struct InclinationConfig {
  double g_local_m_s2 = 9.81;
  double warning_deg = 0.3;
  double alarm_deg = 0.45;
  double hysteresis_deg = 0.05;       // a raised level clears only below threshold − hysteresis
  std::uint32_t debounce_frames = 3;  // consecutive reliable frames to raise or to clear
  // The DC estimate is unreliable (flag, no alarm decision) when its 1σ angle uncertainty
  // exceeds this, or when |DC| is off g_L by more than the magnitude tolerance (the machine is
  // moving so hard that the frame mean is not gravity).
  double max_uncertainty_deg = 0.05;
  double magnitude_tolerance_m_s2 = 0.3;
};

// Small-angle convention: the measured up-vector is R·x̂ with R ≈ I + [ω]×, so
// about_z = atan2(g_y, g_x) (leans towards +y, the feed direction) and
// about_y = atan2(−g_z, g_x) (leans towards −z). total = angle between g and the reference.
struct Tilt {
  double total_deg = kNaN;
  double about_y_deg = kNaN;
  double about_z_deg = kNaN;
  double std_deg = kNaN;  // 1σ of each component from the DC estimate's noise
  bool reliable = false;
};

// dc: the frame's DC vector; dc_std_of_mean: per-axis σ of that mean (σ_sample/√n);
// reference_up: the field-registered gravity direction (+x when frames are already rotated by
// R_f R_a).
[[nodiscard]] Tilt measure_tilt(const Eigen::Vector3d& dc, const Eigen::Vector3d& dc_std_of_mean,
                                const Eigen::Vector3d& reference_up, const InclinationConfig& c);

struct InclinationState {
  bool warning = false;
  bool alarm = false;
  bool latched = false;     // set when the alarm is raised; cleared only by reset_latch()
  bool unreliable = false;  // the last frame could not be judged
};

class InclinationMonitor {
 public:
  explicit InclinationMonitor(const InclinationConfig& config) : config_(config) {}

  const InclinationState& update(const Tilt& tilt);

  // Acknowledge: clears the latch. An alarm still active latches again at once.
  void reset_latch();

  [[nodiscard]] const InclinationState& state() const { return state_; }

 private:
  // One debounced level with hysteresis: raise after N frames ≥ threshold, clear after N frames
  // < threshold − hysteresis.
  struct Level {
    bool active = false;
    std::uint32_t pending = 0;
    bool step(double tilt_deg, double threshold, double hysteresis, std::uint32_t n);
  };
  InclinationConfig config_;
  InclinationState state_{};
  Level warning_{};
  Level alarm_{};
};

}  // namespace orbitmon::core
