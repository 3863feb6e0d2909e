// phi_g (eq. 27-28): unbiased, consistent spread, sign-invariant, undefined near circular.
#include "orbitmon/core/phi_g.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "orbitmon/core/analyzer.hpp"
#include "orbitmon/core/pca.hpp"
#include "synthetic.hpp"

namespace orbitmon::core {
namespace {

TEST(PhiG, FoldsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(fold_axis_angle_deg(90.0), 90.0);
  EXPECT_DOUBLE_EQ(fold_axis_angle_deg(-90.0), 90.0);
  EXPECT_DOUBLE_EQ(fold_axis_angle_deg(120.0), -60.0);
  EXPECT_DOUBLE_EQ(fold_axis_angle_deg(-135.0), 45.0);
  EXPECT_DOUBLE_EQ(fold_axis_angle_deg(210.0), 30.0);
  EXPECT_TRUE(std::isnan(fold_axis_angle_deg(NAN)));
}

TEST(PhiG, AxisAngleIsSignInvariant) {
  for (double deg = -179.0; deg < 180.0; deg += 7.3) {
    const double r = deg * M_PI / 180.0;
    const double a = phi_g_deg_from_axis(std::cos(r), std::sin(r));
    const double b = phi_g_deg_from_axis(-std::cos(r), -std::sin(r));
    EXPECT_NEAR(a, b, 1e-12) << deg;
    EXPECT_NEAR(a, fold_axis_angle_deg(deg), 1e-9) << deg;
  }
}

// The closed form from the covariance and the angle of the PCA's major axis agree, and flipping
// the PCA axis sign changes nothing.
TEST(PhiG, CovarianceFormEqualsPcaAxisUnderSignFlip) {
  for (double phi : {-75.0, -30.0, 0.0, 30.0, 60.0, 89.0}) {
    testing::OrbitTruth t = testing::elliptical_orbit();
    t.phi_g_deg = phi;
    const Frame f = testing::make_frame(t, 11);
    const Eigen::Vector3d mean = f.samples.rowwise().mean();
    const Pca p = compute_pca(f.samples, f.size(), mean);
    ASSERT_TRUE(p.valid);
    const Eigen::Vector3d v = p.axes.col(0);
    const double from_cov =
        phi_g_deg_from_covariance(p.covariance(0, 0), p.covariance(0, 1), p.covariance(1, 1));
    // The 3-D axis has a tiny z component from noise; its x-y direction is the 2-D axis.
    EXPECT_NEAR(phi_g_deg_from_axis(v.x(), v.y()), from_cov, 0.05) << phi;
    // Equal up to the rounding of atan2 on the negated arguments (±180° apart before folding).
    EXPECT_NEAR(phi_g_deg_from_axis(-v.x(), -v.y()), phi_g_deg_from_axis(v.x(), v.y()), 1e-12)
        << phi;
  }
}

struct Spread {
  double mean = 0, std = 0, max_abs_z = 0;
};

Spread phi_g_draws(const testing::OrbitTruth& truth, int draws) {
  Analyzer analyzer;
  Features feat;
  Frame frame;
  std::mt19937_64 rng(2020);
  std::vector<double> v;
  for (int i = 0; i < draws; ++i) {
    testing::fill_frame(truth, rng, frame);
    EXPECT_EQ(analyzer.analyze(frame, feat), AnalysisStatus::ok);
    EXPECT_TRUE(feat.phi_g_valid);
    v.push_back(feat.phi_g_deg);
  }
  Spread s;
  for (double x : v) s.mean += x / draws;
  for (double x : v) s.std += (x - s.mean) * (x - s.mean) / (draws - 1);
  s.std = std::sqrt(s.std);
  for (double x : v) s.max_abs_z = std::max(s.max_abs_z, std::abs(x - s.mean) / s.std);
  return s;
}

// Over 120 noise draws: |bias| < 0.05° (the spec), and every draw within 4 σ of the spread
// (P(any |z| > 4 in 120 draws) ≈ 0.8 %, and the seeds are fixed).
TEST(PhiG, LinearAndEllipticalUnbiasedOverNoiseDraws) {
  for (const testing::OrbitTruth& base : {testing::linear_orbit(), testing::elliptical_orbit()}) {
    for (double phi : {30.0, -62.5}) {
      testing::OrbitTruth t = base;
      t.phi_g_deg = phi;
      t.noise_std = Eigen::Vector3d::Constant(2.0);
      const Spread s = phi_g_draws(t, 120);
      EXPECT_LT(std::abs(s.mean - phi), 0.05) << "A1=" << t.semi_major << " phi=" << phi;
      EXPECT_LT(s.max_abs_z, 4.0) << "A1=" << t.semi_major << " phi=" << phi;
      EXPECT_GT(s.std, 0.0);
    }
  }
}

TEST(PhiG, UndefinedForCircularOrbit) {
  Analyzer analyzer;
  Features feat;
  const Frame f = testing::make_frame(testing::circular_orbit(), 5);
  ASSERT_EQ(analyzer.analyze(f, feat), AnalysisStatus::ok);
  EXPECT_FALSE(feat.phi_g_valid);
  EXPECT_TRUE(std::isnan(feat.phi_g_deg));
}

}  // namespace
}  // namespace orbitmon::core
