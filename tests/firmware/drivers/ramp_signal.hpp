#pragma once
// A signal that numbers the chip's accelerometer samples, so a test can tell a lost, repeated or
// reordered sample from a good one: sample k (at chip time k × 250 µs) reads
// x = 8000 + k mod 8000 counts, y = -5000, z = -1000 - k mod 5000 at ±16 g. Values stay far from
// the temperature reading (1335 at 25 °C), so a shifted record always shows in the
// temperature slot.

#include <cmath>
#include <cstdint>

#include "orbitmon/hil_sim/chip_signal.hpp"

namespace orbitmon::firmware::testing {

inline constexpr double kCountsToMs2 = hil_sim::kStandardGravity_m_s2 / 2048.0;
inline constexpr std::int16_t kRampBase = 8000;
inline constexpr int kRampPeriod = 8000;

class RampSignal final : public hil_sim::ChipSignal {
 public:
  explicit RampSignal(double clock_error = 0.0, double temperature_c = 25.0)
      : clock_error_(clock_error), temperature_c_(temperature_c) {}
  Eigen::Vector3d acceleration_m_s2(double t_s) override {
    const auto k = static_cast<std::int64_t>(std::llround(t_s * 4000.0 * (1.0 + clock_error_)));
    return Eigen::Vector3d(static_cast<double>(kRampBase + k % kRampPeriod), -5000.0,
                           static_cast<double>(-1000 - k % 5000)) *
           kCountsToMs2;
  }
  double temperature_c(double) override { return temperature_c_; }

 private:
  double clock_error_;
  double temperature_c_;
};

// The step between two ramp samples' x values (1 for consecutive samples).
inline int ramp_step(std::int16_t from_x, std::int16_t to_x) {
  return ((to_x - from_x) % kRampPeriod + kRampPeriod) % kRampPeriod;
}

}  // namespace orbitmon::firmware::testing
