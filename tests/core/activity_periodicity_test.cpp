#include <gtest/gtest.h>

#include <cmath>

#include "orbitmon/core/activity.hpp"
#include "orbitmon/core/periodicity.hpp"
#include "synthetic.hpp"

namespace orbitmon::core {
namespace {

TEST(Activity, RunningWhenInPlaneSigmaDominates) {
  const Frame f = testing::make_frame(testing::linear_orbit(), 1);
  const Activity a = check_activity(f.samples, 3.0);
  EXPECT_TRUE(a.running);
  // σx = 40 cos30°/√2 ≈ 24.5 over σz = 1.
  EXPECT_NEAR(a.ratio, 40.0 * std::cos(M_PI / 6) / std::sqrt(2.0), 1.0);
}

TEST(Activity, DormantWhenNoiseOnly) {
  const Frame f = testing::make_frame(testing::dormant_machine(), 1);
  const Activity a = check_activity(f.samples, 3.0);
  EXPECT_FALSE(a.running);
  EXPECT_LT(a.ratio, 1.2);  // equal σ: ratio of two σ̂, SE ≈ 2 %
}

TEST(Activity, QuietZAxis) {
  Samples s = Samples::Zero(3, 100);
  EXPECT_FALSE(check_activity(s, 3.0).running);
  s(0, 5) = 1.0;
  EXPECT_TRUE(check_activity(s, 3.0).running);
}

TEST(Periodicity, KeepsWholePeriods) {
  const Trim t = trim_to_whole_periods(2048, 2048.0, 15.37);
  EXPECT_TRUE(t.valid);
  EXPECT_EQ(t.periods, 15.0);
  EXPECT_EQ(t.samples, std::llround(15.0 * 2048.0 / 15.37));  // 1998.7 → 1999
  const Trim exact = trim_to_whole_periods(2048, 2048.0, 16.0);
  EXPECT_EQ(exact.samples, 2048);
  EXPECT_EQ(exact.periods, 16.0);
}

TEST(Periodicity, LessThanOnePeriodIsInvalid) {
  const Trim t = trim_to_whole_periods(2048, 2048.0, 0.5);
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.samples, 2048);
  EXPECT_FALSE(trim_to_whole_periods(2048, 2048.0, 0.0).valid);
  EXPECT_FALSE(trim_to_whole_periods(2048, 2048.0, NAN).valid);
}

}  // namespace
}  // namespace orbitmon::core
