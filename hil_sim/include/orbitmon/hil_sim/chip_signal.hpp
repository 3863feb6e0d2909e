#pragma once
// What the simulated MPU-9250 measures: the seam between hil_sim's physics and its chip model.
// The physics applies gains, offsets, noise and axis misalignment; the chip only samples at its
// own (erroneous) clock, quantises (2048 LSB/g at ±16 g) and saturates (int16 clamp).

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace orbitmon::hil_sim {

// 1 g as the chip's sensitivity is specified (LSB/g): standard gravity.
inline constexpr double kStandardGravity_m_s2 = 9.80665;

class ChipSignal {
 public:
  virtual ~ChipSignal() = default;
  // Specific force in CHIP axes, m/s², at true time t_s (seconds on the Clock's time line).
  // The chip calls this once per accelerometer sample with non-decreasing t_s.
  virtual Eigen::Vector3d acceleration_m_s2(double t_s) = 0;
  // Die temperature, °C, at true time t_s; called once per FIFO sample, t_s non-decreasing.
  virtual double temperature_c(double t_s) = 0;
};

// A chip at rest: a fixed specific force (e.g. gravity on one axis) and temperature.
class ConstantSignal final : public ChipSignal {
 public:
  explicit ConstantSignal(Eigen::Vector3d acceleration_m_s2 = {kStandardGravity_m_s2, 0.0, 0.0},
                          double temperature_c = 25.0)
      : acceleration_(acceleration_m_s2), temperature_(temperature_c) {}
  Eigen::Vector3d acceleration_m_s2(double) override { return acceleration_; }
  double temperature_c(double) override { return temperature_; }

 private:
  Eigen::Vector3d acceleration_;
  double temperature_;
};

// offset + amplitude · sin(2π f t + phase), per axis, at a fixed temperature.
class SineSignal final : public ChipSignal {
 public:
  SineSignal(Eigen::Vector3d offset_m_s2, Eigen::Vector3d amplitude_m_s2, double frequency_hz,
             Eigen::Vector3d phase_rad = Eigen::Vector3d::Zero(), double temperature_c = 25.0)
      : offset_(offset_m_s2),
        amplitude_(amplitude_m_s2),
        frequency_hz_(frequency_hz),
        phase_(phase_rad),
        temperature_(temperature_c) {}
  Eigen::Vector3d acceleration_m_s2(double t_s) override {
    const double wt = 2.0 * std::numbers::pi * frequency_hz_ * t_s;
    return offset_ +
           amplitude_.cwiseProduct(Eigen::Vector3d(
               std::sin(wt + phase_.x()), std::sin(wt + phase_.y()), std::sin(wt + phase_.z())));
  }
  double temperature_c(double) override { return temperature_; }

 private:
  Eigen::Vector3d offset_;
  Eigen::Vector3d amplitude_;
  double frequency_hz_;
  Eigen::Vector3d phase_;
  double temperature_;
};

}  // namespace orbitmon::hil_sim
