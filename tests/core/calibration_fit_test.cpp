// Six-position calibration fit (paper §3.2, §9.1) against Table 2-like truth.
#include "orbitmon/core/calibration_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

namespace orbitmon::core {
namespace {

constexpr double kG = 9.81;
// MPU-9250 class noise: 300 µg/√Hz over ≈1 kHz → 0.09 m/s² RMS per sample; 40 000 samples per
// position as in §9.1 give a position-mean σ of 4.5e-4 m/s² (0.046 mg, 2.6e-3° of tilt).
constexpr double kNoise = 0.09;
constexpr Eigen::Index kSamples = 40000;
constexpr double kLsb = kStandardGravity / 2048.0;  // ±16 g

CalibrationParams table2() {
  CalibrationParams p;
  p.gain = {0.9971, 0.9993, 0.9835};
  p.offset = Eigen::Vector3d(26.8196, 27.4924, 21.1213) * kStandardGravity * 1e-3;
  p.angle_rad = Eigen::Vector3d(3.2975, -1.1998, 0.4977) * M_PI / 180.0;
  return p;
}

// A raw static capture: the inverse model of the true direction, noise, int16 quantisation.
GravityCapture capture(const Eigen::Matrix3d& a, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& reference, std::mt19937_64& rng,
                       double noise = kNoise) {
  const Eigen::Vector3d raw = a.inverse() * (reference - c);
  std::normal_distribution<double> g(0.0, noise);
  Samples s(3, kSamples);
  for (Eigen::Index k = 0; k < kSamples; ++k) {
    for (int i = 0; i < 3; ++i) s(i, k) = std::round((raw[i] + g(rng)) / kLsb) * kLsb;
  }
  return summarize_static(s);
}

std::vector<GravityCapture> captures(const Eigen::Matrix3d& a, const Eigen::Vector3d& c,
                                     const Eigen::Matrix3Xd& ref, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<GravityCapture> out;
  for (Eigen::Index k = 0; k < ref.cols(); ++k) out.push_back(capture(a, c, ref.col(k), rng));
  return out;
}

TEST(CalibrationFit, RecoversTable2Truth) {
  const CalibrationParams truth = table2();
  const AffineMap map = to_affine(truth);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const CalibrationFit fit =
        fit_calibration(captures(map.matrix, map.offset, paper_reference(kG), seed),
                        paper_reference(kG), CalibrationFitConfig{});
    ASSERT_TRUE(fit.accepted) << fit.reason;
    const Eigen::Vector3d angle_truth = truth.angle_rad * 180.0 / M_PI;
    const Eigen::Vector3d offset_truth = truth.offset / (kStandardGravity * 1e-3);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(fit.angle_deg[i], angle_truth[i], 0.02) << i;  // the bounds
      EXPECT_NEAR(fit.gain[i], truth.gain[i], 2e-4) << i;
      EXPECT_NEAR(fit.offset_mg[i], offset_truth[i], 1.0) << i;
      // The reported uncertainty describes the actual error (5σ), and is of the expected size.
      EXPECT_LT(std::abs(fit.angle_deg[i] - angle_truth[i]), 5 * fit.angle_deg_std[i] + 1e-4) << i;
      EXPECT_LT(std::abs(fit.gain[i] - truth.gain[i]), 5 * fit.gain_std[i] + 1e-6) << i;
      EXPECT_GT(fit.angle_deg_std[i], 0.0);
      EXPECT_LT(fit.angle_deg_std[i], 0.01);
    }
    ASSERT_EQ(fit.residual_m_s2.size(), 6u);
    for (double r : fit.residual_m_s2) EXPECT_LT(r, 5e-3);  // ≈ noise of the means
    EXPECT_GT(fit.evaluations, 10);
  }
}

TEST(CalibrationFit, AcceptsTwelvePositionsWithAGeneralReference) {
  const AffineMap map = to_affine(table2());
  Eigen::Matrix3Xd ref(3, 12);
  ref.leftCols(6) = paper_reference(kG);
  const double e = kG / std::sqrt(2.0);
  ref.rightCols(6) << e, e, 0, 0, -e, -e,  //
      e, -e, e, -e, 0, 0,                  //
      0, 0, e, e, e, -e;
  const CalibrationFit fit = fit_calibration(captures(map.matrix, map.offset, ref, 4), ref, {});
  ASSERT_TRUE(fit.accepted) << fit.reason;
  EXPECT_EQ(fit.residual_m_s2.size(), 12u);
  EXPECT_NEAR(fit.angle_deg[0], 3.2975, 0.02);
}

// Cross-axis sensitivity of 1.5 % (symmetric, which no rotation can absorb): the paper's model
// leaves residuals far above the noise and mis-measures an untrained direction; the affine model
// fits to the noise.
TEST(CalibrationFit, AffineModelMattersWithCrossAxisTerms) {
  const AffineMap base = to_affine(table2());
  Eigen::Matrix3d cross;
  cross << 0, 0.015, -0.01, 0.015, 0, 0.012, -0.01, 0.012, 0;
  const Eigen::Matrix3d a = base.matrix + cross;
  const auto pos = captures(a, base.offset, paper_reference(kG), 5);
  CalibrationFitConfig cfg9;
  cfg9.max_residual_m_s2 = 1.0;  // let the wrong model finish so its errors can be compared
  CalibrationFitConfig cfg12 = cfg9;
  cfg12.model = CalibrationModelKind::affine12;
  const CalibrationFit fit9 = fit_calibration(pos, paper_reference(kG), cfg9);
  const CalibrationFit fit12 = fit_calibration(pos, paper_reference(kG), cfg12);
  ASSERT_TRUE(fit12.accepted) << fit12.reason;
  const double worst9 = *std::max_element(fit9.residual_m_s2.begin(), fit9.residual_m_s2.end());
  const double worst12 = *std::max_element(fit12.residual_m_s2.begin(), fit12.residual_m_s2.end());
  EXPECT_LT(worst12, 5e-3);
  EXPECT_GT(worst9, 0.03);
  // An untrained, diagonal direction.
  std::mt19937_64 rng(6);
  const Eigen::Vector3d diag = Eigen::Vector3d(1, 1, 1).normalized() * kG;
  const GravityCapture probe = capture(a, base.offset, diag, rng);
  EXPECT_LT((apply_calibration(fit12.map, probe.mean) - diag).norm(), 5e-3);
  EXPECT_GT((apply_calibration(fit9.map, probe.mean) - diag).norm(), 0.05);
  // With the default residual bound the paper's model is refused, naming a position.
  const CalibrationFit strict = fit_calibration(pos, paper_reference(kG), CalibrationFitConfig{});
  EXPECT_FALSE(strict.accepted);
}

TEST(CalibrationFit, RefusesDegenerateInputWithAReason) {
  const AffineMap map = to_affine(table2());
  const Eigen::Matrix3Xd ref = paper_reference(kG);
  auto pos = captures(map.matrix, map.offset, ref, 8);

  auto same = pos;
  same[3] = same[0];  // the module was not turned between positions 1 and 4
  CalibrationFit f = fit_calibration(same, ref, {});
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("positions 1 and 4 read the same direction"), std::string::npos)
      << f.reason;

  Eigen::Matrix3Xd no_z = ref;  // z never measured: two more x positions instead
  no_z.col(2) << kG, 0, 0;
  no_z.col(5) << -kG, 0, 0;
  f = fit_calibration(pos, no_z, {});
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("do not cover all three axes"), std::string::npos) << f.reason;

  std::mt19937_64 rng(9);
  auto moving = pos;
  moving[2] = capture(map.matrix, map.offset, ref.col(2), rng, 0.8);
  f = fit_calibration(moving, ref, {});
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("position 3 was not still"), std::string::npos) << f.reason;

  f = fit_calibration({pos.begin(), pos.begin() + 5}, ref.leftCols(5), {});
  EXPECT_NE(f.reason.find("at least six"), std::string::npos) << f.reason;
  f = fit_calibration(pos, ref.leftCols(5), {});
  EXPECT_NE(f.reason.find("reference matrix has 5 columns"), std::string::npos) << f.reason;

  auto empty = pos;
  empty[1] = GravityCapture{};
  f = fit_calibration(empty, ref, {});
  EXPECT_NE(f.reason.find("position 2 has no usable data"), std::string::npos) << f.reason;
}

TEST(CalibrationFit, RefusesOutOfToleranceParameters) {
  CalibrationParams bad = table2();
  bad.offset.z() = 95.0 * kStandardGravity * 1e-3;  // beyond ±80 mg
  const AffineMap map = to_affine(bad);
  const CalibrationFit f = fit_calibration(
      captures(map.matrix, map.offset, paper_reference(kG), 10), paper_reference(kG), {});
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("offset z"), std::string::npos) << f.reason;
  CalibrationParams weak = table2();
  weak.gain.y() = 0.93;
  const AffineMap m2 = to_affine(weak);
  const CalibrationFit g = fit_calibration(captures(m2.matrix, m2.offset, paper_reference(kG), 11),
                                           paper_reference(kG), {});
  EXPECT_FALSE(g.accepted);
  EXPECT_NE(g.reason.find("gain y"), std::string::npos) << g.reason;
}

}  // namespace
}  // namespace orbitmon::core
