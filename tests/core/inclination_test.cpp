// Inclination monitor (paper §6.5): tilt measurement and the debounced, latched alarm.
#include "orbitmon/core/inclination.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace orbitmon::core {
namespace {

constexpr double kG = 9.81;

Eigen::Vector3d tilted(double about_y_deg, double about_z_deg) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(about_z_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(about_y_deg * M_PI / 180, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  return r * Eigen::Vector3d(kG, 0, 0);
}

const Eigen::Vector3d kQuiet = Eigen::Vector3d::Constant(0.09 / std::sqrt(2048.0));

Tilt tilt_of(double deg, const InclinationConfig& c = {}) {
  return measure_tilt(tilted(0.0, deg), kQuiet, Eigen::Vector3d::UnitX(), c);
}

TEST(Inclination, ComponentsFollowTheDocumentedConvention) {
  const Tilt t = measure_tilt(tilted(0.4, 0.0), kQuiet, Eigen::Vector3d::UnitX(), {});
  EXPECT_NEAR(t.about_y_deg, 0.4, 1e-9);
  EXPECT_NEAR(t.about_z_deg, 0.0, 1e-9);
  EXPECT_NEAR(t.total_deg, 0.4, 1e-9);
  const Tilt u = measure_tilt(tilted(0.0, -0.7), kQuiet, Eigen::Vector3d::UnitX(), {});
  EXPECT_NEAR(u.about_z_deg, -0.7, 1e-9);
  EXPECT_NEAR(u.total_deg, 0.7, 1e-9);
  EXPECT_TRUE(u.reliable);
  // σ of the mean 2e-3 m/s² over 9.81 → 0.0115°.
  EXPECT_NEAR(u.std_deg, 0.09 / std::sqrt(2048.0) / kG * 180 / M_PI, 1e-9);
}

TEST(Inclination, TiltIsRelativeToTheReference) {
  const Eigen::Vector3d reference = tilted(1.0, 2.0);
  const Tilt t = measure_tilt(reference, kQuiet, reference, {});
  EXPECT_NEAR(t.total_deg, 0.0, 1e-6);
}

TEST(Inclination, StepRaisesAlarmAfterExactlyTheDebounceCount) {
  InclinationConfig c;
  c.debounce_frames = 4;
  InclinationMonitor m(c);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(m.update(tilt_of(0.0)).alarm);
  // 0.5° step: above warning 0.3° and alarm 0.45°.
  for (std::uint32_t i = 1; i < c.debounce_frames; ++i) {
    const InclinationState& s = m.update(tilt_of(0.5));
    EXPECT_FALSE(s.alarm) << "frame " << i;
    EXPECT_FALSE(s.warning) << "frame " << i;
  }
  const InclinationState& s = m.update(tilt_of(0.5));
  EXPECT_TRUE(s.alarm);
  EXPECT_TRUE(s.warning);
  EXPECT_TRUE(s.latched);
}

TEST(Inclination, ClearsWithHysteresisAndStaysLatched) {
  InclinationConfig c;
  c.debounce_frames = 2;
  InclinationMonitor m(c);
  for (int i = 0; i < 2; ++i) m.update(tilt_of(0.5));
  ASSERT_TRUE(m.state().alarm);
  // 0.42° is below the alarm threshold 0.45° but inside the hysteresis band: stays.
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(m.update(tilt_of(0.42)).alarm);
  // Below 0.45 − 0.05: clears after the debounce count; the latch remains.
  EXPECT_TRUE(m.update(tilt_of(0.39)).alarm);
  EXPECT_FALSE(m.update(tilt_of(0.39)).alarm);
  EXPECT_TRUE(m.state().warning);  // 0.39° is still above the warning threshold
  EXPECT_TRUE(m.state().latched);
  m.reset_latch();
  EXPECT_FALSE(m.state().latched);
}

TEST(Inclination, ResetWhileStillAlarmingLatchesAgain) {
  InclinationConfig c;
  c.debounce_frames = 1;
  InclinationMonitor m(c);
  m.update(tilt_of(0.6));
  m.reset_latch();
  EXPECT_TRUE(m.state().latched);
}

// A machine moving so hard the frame mean is not gravity gives unreliable frames: no alarm, a
// flag, and no progress towards the debounce count.
TEST(Inclination, MovingMachineNeverAlarms) {
  InclinationConfig c;
  c.debounce_frames = 2;
  InclinationMonitor m(c);
  const Eigen::Vector3d noisy = Eigen::Vector3d::Constant(0.05);  // σ of mean → 0.29°
  for (int i = 0; i < 20; ++i) {
    const Tilt t = measure_tilt(tilted(0.0, 2.0), noisy, Eigen::Vector3d::UnitX(), c);
    EXPECT_FALSE(t.reliable);
    const InclinationState& s = m.update(t);
    EXPECT_FALSE(s.alarm);
    EXPECT_TRUE(s.unreliable);
  }
  // |DC| far from g_L (1.1 g): unreliable as well.
  EXPECT_FALSE(measure_tilt(1.1 * tilted(0, 2.0), kQuiet, Eigen::Vector3d::UnitX(), c).reliable);
  // An unreliable frame breaks the run of consecutive frames.
  m.update(tilt_of(0.6));
  m.update(measure_tilt(tilted(0.0, 2.0), noisy, Eigen::Vector3d::UnitX(), c));
  EXPECT_FALSE(m.update(tilt_of(0.6)).alarm);
  EXPECT_TRUE(m.update(tilt_of(0.6)).alarm);
}

}  // namespace
}  // namespace orbitmon::core
