// The orbit-type debounce: N consecutive analysed frames of a new type before the published type
// changes; interrupted runs and unanalysable frames start the count again.
#include <gtest/gtest.h>

#include "service/orbit_type_debounce.hpp"

namespace orbitmon::firmware {
namespace {

using core::OrbitType;

TEST(OrbitTypeDebounce, FirstFrameSetsTheTypeWithoutAChange) {
  OrbitTypeDebounce d(3);
  EXPECT_FALSE(d.known());
  EXPECT_FALSE(d.update(OrbitType::elliptical));
  EXPECT_TRUE(d.known());
  EXPECT_EQ(d.published(), OrbitType::elliptical);
  EXPECT_EQ(d.changes(), 0u);
}

TEST(OrbitTypeDebounce, ChangesOnTheNthConsecutiveFrame) {
  OrbitTypeDebounce d(3);
  (void)d.update(OrbitType::elliptical);
  EXPECT_FALSE(d.update(OrbitType::linear));
  EXPECT_EQ(d.pending(), 1u);
  EXPECT_FALSE(d.update(OrbitType::linear));
  EXPECT_EQ(d.published(), OrbitType::elliptical);
  EXPECT_TRUE(d.update(OrbitType::linear));
  EXPECT_EQ(d.published(), OrbitType::linear);
  EXPECT_EQ(d.pending(), 0u);
  EXPECT_EQ(d.changes(), 1u);
  EXPECT_FALSE(d.update(OrbitType::linear));
}

TEST(OrbitTypeDebounce, AnInterruptionStartsTheCountAgain) {
  OrbitTypeDebounce d(3);
  (void)d.update(OrbitType::elliptical);
  (void)d.update(OrbitType::linear);
  (void)d.update(OrbitType::linear);
  EXPECT_FALSE(d.update(OrbitType::elliptical));  // back: the run is gone
  EXPECT_EQ(d.pending(), 0u);
  (void)d.update(OrbitType::linear);
  (void)d.update(OrbitType::circular);  // another new type starts its own run
  EXPECT_EQ(d.pending(), 1u);
  d.skip();  // a frame that could not be analysed breaks the run too
  EXPECT_EQ(d.pending(), 0u);
  EXPECT_FALSE(d.update(OrbitType::circular));
  EXPECT_FALSE(d.update(OrbitType::circular));
  EXPECT_TRUE(d.update(OrbitType::circular));
  EXPECT_EQ(d.published(), OrbitType::circular);
}

TEST(OrbitTypeDebounce, FlappingAtABoundaryNeverChangesThePublishedType) {
  OrbitTypeDebounce d(2);
  (void)d.update(OrbitType::elliptical);
  for (int i = 0; i < 50; ++i) {
    EXPECT_FALSE(d.update(i % 2 == 0 ? OrbitType::circular : OrbitType::elliptical));
  }
  EXPECT_EQ(d.published(), OrbitType::elliptical);
  EXPECT_EQ(d.changes(), 0u);
}

TEST(OrbitTypeDebounce, OneFrameMeansImmediate) {
  OrbitTypeDebounce d(0);  // clamped to 1
  (void)d.update(OrbitType::dormant);
  EXPECT_TRUE(d.update(OrbitType::linear));
}

}  // namespace
}  // namespace orbitmon::firmware
