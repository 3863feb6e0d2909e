// Variable-projection frequency estimation against the Cramér-Rao bound (DESIGN.md §5).
#include "orbitmon/core/sine_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <numbers>
#include <random>

#include "synthetic.hpp"

namespace orbitmon::core {
namespace {

using testing::OrbitTruth;

constexpr std::array<bool, kAxes> kXY{true, true, false};

SineFit fit_frame(const OrbitTruth& truth, std::uint64_t seed, AnalysisConfig cfg = {}) {
  SineFitter fitter(cfg);
  const Frame f = testing::make_frame(truth, seed);
  return fitter.fit(f.samples, f.sample_rate_hz, kXY);
}

// An efficient estimator's error is N(0, CRLB); 5 σ is exceeded with probability 6e-7.
TEST(SineFit, FrequencyWithinFiveCrlbForThePaperOrbits) {
  for (const OrbitTruth& base :
       {testing::linear_orbit(), testing::elliptical_orbit(), testing::circular_orbit()}) {
    for (double f : {15.37, 15.0, 15.5, 47.8, 100.3}) {
      OrbitTruth t = base;
      t.frequency_hz = f;
      t.noise_std = Eigen::Vector3d::Constant(2.0);
      const double crlb = testing::frequency_crlb_std_hz(t);
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const SineFit r = fit_frame(t, seed);
        ASSERT_TRUE(r.valid);
        EXPECT_LT(std::abs(r.frequency_hz - f), 5.0 * crlb)
            << "f=" << f << " A1=" << t.semi_major << " seed=" << seed;
      }
    }
  }
}

TEST(SineFit, AmplitudesAndPhaseMatchTruth) {
  OrbitTruth t = testing::elliptical_orbit();
  t.noise_std = Eigen::Vector3d::Constant(1.5);
  const SineFit r = fit_frame(t, 7);
  ASSERT_TRUE(r.valid);
  const Eigen::Vector3d u = testing::major_axis(t);
  const Eigen::Vector3d v = testing::minor_axis(t);
  for (int a = 0; a < 2; ++a) {
    const double truth = std::hypot(t.semi_major * u[a], t.semi_minor * v[a]);
    // var(Â) ≥ 2σ²/N (DESIGN.md §5): 5 σ bound.
    EXPECT_NEAR(r.axis[a].amplitude, truth, 5.0 * std::sqrt(2.0 * 1.5 * 1.5 / 2048.0)) << a;
    EXPECT_NEAR(r.axis[a].amplitude_std, std::sqrt(2.0 * 1.5 * 1.5 / 2048.0), 0.05)
        << "reported amplitude σ on axis " << a;
    EXPECT_NEAR(r.axis[a].residual_std, 1.5, 5.0 * 1.5 / std::sqrt(2.0 * 2048.0));
    EXPECT_NEAR(r.axis[a].offset, t.gravity[a], 5.0 * 1.5 / std::sqrt(2048.0));
  }
}

// The reported σ must describe the real spread: compare with a Monte-Carlo over 200 draws.
// The sample std of 200 draws has a relative standard error of 1/√400 = 5 %, so ±25 % is a
// 5-SE band. The spread must also be efficient: within 15 % of √CRLB (3 SE).
TEST(SineFit, ReportedSigmaMatchesMonteCarloSpread) {
  for (const OrbitTruth& base : {testing::linear_orbit(), testing::elliptical_orbit()}) {
    OrbitTruth t = base;
    t.noise_std = Eigen::Vector3d::Constant(3.0);
    SineFitter fitter(AnalysisConfig{});
    std::mt19937_64 rng(99);
    Frame frame;
    constexpr int kDraws = 200;
    double sum = 0, sum2 = 0, reported = 0;
    for (int i = 0; i < kDraws; ++i) {
      testing::fill_frame(t, rng, frame);
      const SineFit r = fitter.fit(frame.samples, frame.sample_rate_hz, kXY);
      ASSERT_TRUE(r.valid);
      const double e = r.frequency_hz - t.frequency_hz;
      sum += e;
      sum2 += e * e;
      reported += r.frequency_std_hz;
    }
    const double mean = sum / kDraws;
    const double spread = std::sqrt(sum2 / kDraws - mean * mean);
    reported /= kDraws;
    const double crlb = testing::frequency_crlb_std_hz(t);
    EXPECT_NEAR(reported / spread, 1.0, 0.25) << "A1=" << t.semi_major;
    EXPECT_NEAR(spread / crlb, 1.0, 0.15) << "A1=" << t.semi_major;
    EXPECT_LT(std::abs(mean), 4.0 * spread / std::sqrt(kDraws)) << "bias";
  }
}

// Unequal noise per axis switches on the 1/σ² weighting: still within 5 √CRLB.
TEST(SineFit, UnequalAxisNoiseStaysEfficient) {
  OrbitTruth t = testing::elliptical_orbit();
  t.noise_std = Eigen::Vector3d(1.0, 6.0, 1.0);
  const double crlb = testing::frequency_crlb_std_hz(t);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const SineFit r = fit_frame(t, seed);
    ASSERT_TRUE(r.valid);
    EXPECT_LT(std::abs(r.frequency_hz - t.frequency_hz), 5.0 * crlb);
  }
}

// Few periods (the paper's Fig. 7 data has 2.2): the DFT start is rough, the VP refinement
// must still land within 5 σ of truth.
TEST(SineFit, FewPeriodsStillConverges) {
  AnalysisConfig cfg;
  cfg.min_frequency_hz = 0.0;
  SineFitter fitter(cfg);
  const double fs = 2048.0;
  for (double periods : {2.2, 3.6, 5.5}) {
    const double f = periods;  // over exactly one second
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(0.0, 0.5);
    Samples s(3, 2048);
    for (Eigen::Index k = 0; k < s.cols(); ++k) {
      const double th = 2.0 * std::numbers::pi * f * static_cast<double>(k) / fs;
      s(0, k) = 0.5 + std::cos(th) / std::sqrt(2.0) + std::sin(th) / std::sqrt(2.0) + g(rng);
      s(1, k) = g(rng);
      s(2, k) = g(rng);
    }
    const SineFit r = fitter.fit(s, fs, {true, false, false});
    ASSERT_TRUE(r.valid);
    EXPECT_LT(std::abs(r.frequency_hz - f), 5.0 * r.frequency_std_hz) << periods;
  }
}

// The paper's Table 1 (σ = 0.5, n = 1000, ω = 2.2, d = 0.5, a_c = a_s = 1/√2) is reproduced by
// the time axis t = linspace(0, 2π, 1000) at the paper's estimate ω̂ = 2.1841 (integer sample
// index or a centred axis gives near-zero cross terms instead). The table used the σ̂ of its one
// noise draw, so it equals σ̂²(FᵀF)⁻¹: fit that one scale k = σ̂²/σ² and require every entry to
// match to the table's rounding (±0.0005 ×1e-3) plus 1.5 % model slack, with k within
// 3 × √(2/(n−4)) = 13 % of 1.
Eigen::VectorXd table1_time_axis() {
  return Eigen::VectorXd::LinSpaced(1000, 0.0, 2.0 * std::numbers::pi);
}

TEST(SineFit, PaperTable1CovarianceStructure) {
  const Eigen::VectorXd t = table1_time_axis();
  Eigen::MatrixXd f(t.size(), 3);
  f.col(0).setOnes();
  f.col(1) = (2.1841 * t.array()).cos().matrix();
  f.col(2) = (2.1841 * t.array()).sin().matrix();
  const Eigen::Matrix3d model = 0.25 * (f.transpose() * f).inverse() * 1e3;
  Eigen::Matrix3d table;
  table << 0.251, -0.031, -0.020, -0.031, 0.488, -0.028, -0.020, -0.028, 0.513;
  const double k = (model.array() * table.array()).sum() / model.array().square().sum();
  EXPECT_NEAR(k, 1.0, 3.0 * std::sqrt(2.0 / 996.0));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(k * model(i, j), table(i, j), 0.0005 + 0.015 * std::abs(table(i, j)))
          << i << "," << j;
    }
  }
}

// Monte-Carlo check that eq. (20) is the real covariance on that time axis: 600 draws, each
// empirical (co)variance within 4 standard errors √((L_ii L_jj + L_ij²)/M) of σ²(FᵀF)⁻¹.
TEST(SineFit, Table1CovarianceMatchesMonteCarlo) {
  const Eigen::VectorXd t = table1_time_axis();
  const double omega = 2.2, d = 0.5, a = 1.0 / std::sqrt(2.0), sigma = 0.5;
  std::mt19937_64 rng(1057);
  std::normal_distribution<double> g(0.0, sigma);
  constexpr int kDraws = 600;
  Eigen::Matrix<double, 3, kDraws> coefs;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kDraws; ++i) {
    Eigen::VectorXd y(t.size());
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      y[k] = d + a * std::cos(omega * t[k]) + a * std::sin(omega * t[k]) + g(rng);
    }
    const AxisSine r = SineFitter::fit_linear(t, y, omega, 3);
    coefs.col(i) << r.offset, r.a_cos, r.a_sin;
    predicted += r.coef_cov / kDraws;
  }
  const Eigen::Vector3d mean = coefs.rowwise().mean();
  const Eigen::Matrix3d emp =
      (coefs.colwise() - mean) * (coefs.colwise() - mean).transpose() / (kDraws - 1);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double se = std::sqrt(
          (predicted(i, i) * predicted(j, j) + predicted(i, j) * predicted(i, j)) / kDraws);
      EXPECT_NEAR(emp(i, j), predicted(i, j), 4.0 * se) << i << "," << j;
    }
  }
  EXPECT_NEAR(mean[0], d, 4.0 * std::sqrt(predicted(0, 0) / kDraws));
  EXPECT_NEAR(mean[1], a, 4.0 * std::sqrt(predicted(1, 1) / kDraws));
}

TEST(SineFit, RefusesDegenerateInput) {
  SineFitter fitter(AnalysisConfig{});
  Samples s = Samples::Zero(3, 2048);
  EXPECT_FALSE(fitter.fit(s, 2048.0, kXY).valid) << "all-constant frame";
  EXPECT_FALSE(fitter.fit(s, 2048.0, {false, false, false}).valid) << "no active axis";
  Samples tiny = Samples::Ones(3, 8);
  EXPECT_FALSE(fitter.fit(tiny, 2048.0, kXY).valid) << "too few samples";
}

}  // namespace
}  // namespace orbitmon::core
