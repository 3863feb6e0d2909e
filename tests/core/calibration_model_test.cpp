// Calibration model (1)-(4) and registration rotations.
#include "orbitmon/core/calibration_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "orbitmon/core/registration_apply.hpp"

namespace orbitmon::core {
namespace {

Eigen::Matrix3d rx(double a) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}
Eigen::Matrix3d ry(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
Eigen::Matrix3d rz(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

// The paper's Table 2 values.
CalibrationParams table2() {
  CalibrationParams p;
  p.gain = {0.9971, 0.9993, 0.9835};
  p.offset = Eigen::Vector3d(26.8196, 27.4924, 21.1213) * 1e-3 * 9.80665;
  p.angle_rad = Eigen::Vector3d(3.2975, -1.1998, 0.4977) * M_PI / 180.0;
  return p;
}

TEST(CalibrationModel, RotationIsRzRyRxAsEquation3) {
  const Eigen::Vector3d a(0.1, -0.2, 0.3);
  EXPECT_TRUE(chip_rotation(a).isApprox(rz(0.3) * ry(-0.2) * rx(0.1), 1e-14));
}

TEST(CalibrationModel, ForwardMatchesEquation1) {
  const CalibrationParams p = table2();
  const AffineMap m = to_affine(p);
  const Eigen::Vector3d raw(1.0, -9.0, 2.5);
  const Eigen::Vector3d expected =
      p.gain.asDiagonal() *
          (rz(p.angle_rad.z()) * ry(p.angle_rad.y()) * rx(p.angle_rad.x()) * raw) +
      p.offset;
  EXPECT_TRUE(apply_calibration(m, raw).isApprox(expected, 1e-14));
}

TEST(CalibrationModel, InverseRoundTripsOnFrames) {
  const AffineMap m = to_affine(table2());
  Samples s(3, 5);
  s << 9.81, 0, 0, 1, -3, 0, 9.81, 0, 2, 4, 0, 0, 9.81, 7, -1;
  Samples calibrated = s;
  apply_calibration(m, calibrated);
  for (Eigen::Index k = 0; k < s.cols(); ++k) {
    EXPECT_TRUE(invert_calibration(m, calibrated.col(k)).isApprox(s.col(k), 1e-12));
  }
}

TEST(Registration, RotationsComposeFieldAfterAssembly) {
  Registration r;
  r.assembly = rz(0.05);
  r.field = ry(-0.02);
  Samples s(3, 2);
  s << 9.81, 1, 0, 2, 0, 3;
  Samples rotated = s;
  rotate_samples(r.combined(), rotated);
  EXPECT_TRUE(rotated.col(0).isApprox(ry(-0.02) * (rz(0.05) * s.col(0)), 1e-14));
  EXPECT_NEAR(rotated.col(1).norm(), s.col(1).norm(), 1e-12);
}

}  // namespace
}  // namespace orbitmon::core
