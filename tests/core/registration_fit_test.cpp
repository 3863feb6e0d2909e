// Registration R_a / R_f against gravity (paper §6.3-6.4).
#include "orbitmon/core/registration_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "orbitmon/core/analyzer.hpp"
#include "orbitmon/core/registration_apply.hpp"
#include "synthetic.hpp"

namespace orbitmon::core {
namespace {

constexpr double kG = 9.81;
constexpr double kNoise = 0.09;  // MPU-9250 class: 300 µg/√Hz over ~1 kHz ≈ 0.09 m/s² RMS

Eigen::Matrix3d random_rotation(std::mt19937_64& rng, double max_deg) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  const double angle = std::abs(u(rng)) * max_deg * M_PI / 180.0;
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

Samples static_capture(const Eigen::Vector3d& g, Eigen::Index n, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, kNoise);
  Samples s(3, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (int a = 0; a < 3; ++a) s(a, k) = g[a] + noise(rng);
  }
  return s;
}

// After R_a a static frame reads [g_L, 0, 0] within noise: the mean of n samples has σ/√n per
// axis, so 5σ/√n bounds each component.
TEST(Registration, RandomMountingRotationsUpToTenDegreesAreRecovered) {
  std::mt19937_64 rng(7);
  const Eigen::Index n = 4096;
  const double bound = 5.0 * kNoise / std::sqrt(static_cast<double>(n));
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d mount = random_rotation(rng, 10.0);
    Samples s = static_capture(mount * Eigen::Vector3d(kG, 0, 0), n, rng);
    const RegistrationResult r = register_to_gravity(summarize_static(s), RegistrationConfig{});
    ASSERT_TRUE(r.ok()) << r.reason;
    rotate_samples(r.rotation, s);
    const Eigen::Vector3d m = s.rowwise().mean();
    EXPECT_NEAR(m.x(), kG, bound);
    EXPECT_NEAR(m.y(), 0.0, bound);
    EXPECT_NEAR(m.z(), 0.0, bound);
    // Only the tilt part of the mount is observable; its estimate scatters with the direction
    // noise, whose reported 1σ is √2·σ/(g√n) (two perpendicular components): 5σ bound.
    const double expected_std = std::sqrt(2.0) * kNoise / std::sqrt(double(n)) / kG * 180 / M_PI;
    EXPECT_NEAR(r.angle_std_deg, expected_std, 0.05 * expected_std);  // σ̂ per axis: ±2 % at n=4096
    EXPECT_NEAR(r.rotation_deg, std::acos((mount * Eigen::Vector3d::UnitX()).x()) * 180.0 / M_PI,
                5.0 * r.angle_std_deg);
  }
}

TEST(Registration, AssemblyThenFieldGivesGravityOnX) {
  std::mt19937_64 rng(11);
  const Eigen::Matrix3d mount = random_rotation(rng, 8.0);
  const Eigen::Matrix3d field_tilt = random_rotation(rng, 3.0);
  // Assembly on a level machine.
  Samples a = static_capture(mount.transpose() * Eigen::Vector3d(kG, 0, 0), 4096, rng);
  const RegistrationResult ra = register_to_gravity(summarize_static(a), {});
  ASSERT_TRUE(ra.ok());
  // In the field the machine is tilted: gravity seen by the housing changes.
  Samples f = static_capture(mount.transpose() * field_tilt.transpose() * Eigen::Vector3d(kG, 0, 0),
                             4096, rng);
  rotate_samples(ra.rotation, f);
  const RegistrationResult rf = register_to_gravity(summarize_static(f), {});
  ASSERT_TRUE(rf.ok());
  rotate_samples(rf.rotation, f);
  const Eigen::Vector3d m = f.rowwise().mean();
  const double bound = 5.0 * kNoise / 64.0;
  EXPECT_NEAR(m.x(), kG, bound);
  EXPECT_NEAR(m.y(), 0.0, bound);
  EXPECT_NEAR(m.z(), 0.0, bound);
}

// The paper's SVD form (eq. 22): whatever sign the solver returns, the registration is the same.
TEST(Registration, SingularVectorSignDoesNotFlipTheResult) {
  std::mt19937_64 rng(3);
  const Eigen::Matrix3d mount = random_rotation(rng, 10.0);
  const Samples s = static_capture(mount * Eigen::Vector3d(kG, 0, 0), 2048, rng);
  const Eigen::Vector3d mean = s.rowwise().mean();
  const Eigen::Vector3d v = principal_gravity_direction(s);
  const Eigen::Matrix3d r_plus = shortest_arc_to_up(orient_like(v, mean));
  const Eigen::Matrix3d r_minus = shortest_arc_to_up(orient_like(-v, mean));
  EXPECT_TRUE(r_plus.isApprox(r_minus, 1e-15));
  // The SVD direction and the mean direction agree to well below the noise (σ/(g√n) ≈ 2e-4 rad).
  EXPECT_LT(std::acos(std::min(1.0, v.dot(mean.normalized()))), 1e-4);
  EXPECT_TRUE((r_plus * v).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(Registration, FieldRegistrationOnARunningMachine) {
  testing::OrbitTruth t = testing::elliptical_orbit();
  std::mt19937_64 rng(5);
  const Eigen::Matrix3d tilt = random_rotation(rng, 3.0);
  t.gravity = tilt * Eigen::Vector3d(kG, 0, 0);
  t.noise_std = Eigen::Vector3d::Constant(1.0);
  Analyzer analyzer;
  Features feat;
  GravityCapture pooled;
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(analyzer.analyze(testing::make_frame(t, 100 + i), feat), AnalysisStatus::ok);
    pooled = combine(pooled, summarize_running(feat));
  }
  ASSERT_TRUE(pooled.running);
  const RegistrationResult r = register_to_gravity(pooled, {});
  ASSERT_TRUE(r.ok()) << r.reason;
  // The orbit averages out over whole periods; what is left is σ/√n per axis of the DC vector.
  const Eigen::Vector3d g = r.rotation * t.gravity;
  const double bound = 5.0 * 1.0 / std::sqrt(pooled.samples);
  EXPECT_NEAR(g.y(), 0.0, bound);
  EXPECT_NEAR(g.z(), 0.0, bound);
  // Reported direction σ: √2·σ/(g√n) with the residual σ = 1 m/s² (σ̂ within a few %).
  const double expected_std = std::sqrt(2.0) * 1.0 / std::sqrt(pooled.samples) / kG * 180 / M_PI;
  EXPECT_NEAR(r.angle_std_deg, expected_std, 0.1 * expected_std);
}

TEST(Registration, RefusesBadCapturesWithAReason) {
  std::mt19937_64 rng(9);
  // Moving: spread far above the stillness bound.
  Samples moving = static_capture(Eigen::Vector3d(kG, 0, 0), 2048, rng);
  for (Eigen::Index k = 0; k < moving.cols(); ++k) moving(1, k) += 3.0 * std::sin(0.1 * double(k));
  RegistrationResult r = register_to_gravity(summarize_static(moving), {});
  EXPECT_EQ(r.error, RegistrationError::not_still);
  EXPECT_NE(r.reason.find("not still"), std::string::npos);
  // Magnitude off g_L (wrong calibration gain of 5 %).
  r = register_to_gravity(
      summarize_static(static_capture(Eigen::Vector3d(1.05 * kG, 0, 0), 2048, rng)), {});
  EXPECT_EQ(r.error, RegistrationError::magnitude_mismatch);
  EXPECT_NE(r.reason.find("g_L"), std::string::npos);
  // Too short, and nothing at all.
  r = register_to_gravity(summarize_static(static_capture(Eigen::Vector3d(kG, 0, 0), 50, rng)), {});
  EXPECT_EQ(r.error, RegistrationError::too_few_samples);
  r = register_to_gravity(GravityCapture{}, {});
  EXPECT_EQ(r.error, RegistrationError::non_finite);
  // A dormant frame is no running capture.
  Features dormant;
  EXPECT_FALSE(std::isfinite(summarize_running(dormant).mean.x()));
}

TEST(Registration, UpsideDownStillGivesAProperRotation) {
  const Eigen::Matrix3d r = shortest_arc_to_up(Eigen::Vector3d(-1, 0, 0));
  EXPECT_TRUE((r * Eigen::Vector3d(-1, 0, 0)).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace orbitmon::core
