#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "orbitmon/hil_sim/piecewise_linear.hpp"

namespace orbitmon::hil_sim {
namespace {

TEST(PiecewiseLinear, InterpolatesHoldsAndSteps) {
  PiecewiseLinear f;
  f.add_knot(0.0, 10.0);
  f.add_knot(10.0, 20.0);  // ramp
  f.add_knot(20.0, 20.0);  // hold
  f.add_knot(20.0, 5.0);   // step down at 20
  EXPECT_DOUBLE_EQ(f.value(-1.0), 10.0);
  EXPECT_DOUBLE_EQ(f.value(5.0), 15.0);
  EXPECT_DOUBLE_EQ(f.value(15.0), 20.0);
  EXPECT_DOUBLE_EQ(f.value(19.999), 20.0);
  EXPECT_DOUBLE_EQ(f.value(20.0), 5.0);  // right-continuous
  EXPECT_DOUBLE_EQ(f.value(99.0), 5.0);
  EXPECT_DOUBLE_EQ(f.last_value(), 5.0);
}

TEST(PiecewiseLinear, IntegralIsExactAndContinuousAcrossSteps) {
  PiecewiseLinear f;
  f.add_knot(0.0, 10.0);
  f.add_knot(10.0, 20.0);
  f.add_knot(10.0, 0.0);
  EXPECT_DOUBLE_EQ(f.integral(0.0), 0.0);
  EXPECT_DOUBLE_EQ(f.integral(4.0), 10.0 * 4.0 + 0.5 * 4.0 * 4.0);
  EXPECT_DOUBLE_EQ(f.integral(10.0), 150.0);
  EXPECT_DOUBLE_EQ(f.integral(12.0), 150.0);  // value 0 after the step
  EXPECT_DOUBLE_EQ(f.integral(-2.0), -20.0);  // held first value before the first knot
}

TEST(PiecewiseLinear, RefusesTimeGoingBackAndNonFiniteKnots) {
  PiecewiseLinear f(1.0);
  f.add_knot(5.0, 2.0);
  EXPECT_THROW(f.add_knot(4.0, 0.0), std::invalid_argument);
  EXPECT_THROW(f.add_knot(6.0, std::nan("")), std::invalid_argument);
  EXPECT_DOUBLE_EQ(PiecewiseLinear().value(3.0), 0.0);
}

}  // namespace
}  // namespace orbitmon::hil_sim
