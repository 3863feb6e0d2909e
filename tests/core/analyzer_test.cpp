// The whole pipeline on the paper's three orbits and a dormant machine.
#include "orbitmon/core/analyzer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "synthetic.hpp"

namespace orbitmon::core {
namespace {

Features analyze(const testing::OrbitTruth& t, std::uint64_t seed = 1) {
  Analyzer analyzer;
  Features f;
  EXPECT_EQ(analyzer.analyze(testing::make_frame(t, seed), f), AnalysisStatus::ok);
  return f;
}

TEST(Analyzer, OrbitTypeForThePaperScenarios) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    EXPECT_EQ(analyze(testing::linear_orbit(), seed).orbit_type, OrbitType::linear);
    EXPECT_EQ(analyze(testing::elliptical_orbit(), seed).orbit_type, OrbitType::elliptical);
    EXPECT_EQ(analyze(testing::circular_orbit(), seed).orbit_type, OrbitType::circular);
  }
}

TEST(Analyzer, NoiseCorrectedAxisRatioMatchesTruth) {
  // λ3 removes the noise floor, so b/a is unbiased; its spread at σ = 1, N ≈ 2000 is ~1e-3.
  const Features e = analyze(testing::elliptical_orbit());
  EXPECT_NEAR(e.pca.axis_ratio, 21.5 / 34.0, 0.01);
  const Features c = analyze(testing::circular_orbit());
  EXPECT_NEAR(c.pca.axis_ratio, 27.4 / 29.0, 0.01);
}

TEST(Analyzer, DormantFrameHasNoiseLevelsButNoOscillationValues) {
  testing::OrbitTruth t = testing::dormant_machine();
  t.noise_std = Eigen::Vector3d(0.05, 0.05, 0.05);
  const Features f = analyze(t);
  EXPECT_TRUE(f.dormant);
  EXPECT_EQ(f.orbit_type, OrbitType::dormant);
  EXPECT_TRUE(std::isnan(f.sine.frequency_hz));
  EXPECT_TRUE(std::isnan(f.phi_g_deg));
  EXPECT_FALSE(f.phi_g_valid);
  EXPECT_TRUE(std::isnan(f.pc_amplitude[0]));
  EXPECT_TRUE(std::isnan(f.pdf[0].amplitude_R));
  EXPECT_TRUE(std::isnan(f.efd.semi_major));
  EXPECT_TRUE(std::isnan(f.spectral[0].a_max));
  for (int a = 0; a < kAxes; ++a) {
    // σ̂ of 2048 samples: relative SE 1/√(2·2048) ≈ 1.6 %; allow 5 SE.
    EXPECT_NEAR(f.axis[a].std_dev, 0.05, 0.05 * 0.08) << a;
    EXPECT_TRUE(std::isfinite(f.axis[a].rms_acc)) << a;
  }
  // Gravity = mean of the whole frame: SE σ/√N = 1.1e-3.
  EXPECT_NEAR(f.gravity.x(), 9.81, 5.0 * 0.05 / std::sqrt(2048.0));
  EXPECT_NEAR(f.gravity.y(), 0.0, 5.0 * 0.05 / std::sqrt(2048.0));
}

TEST(Analyzer, RunningFrameReportsEveryQuantity) {
  testing::OrbitTruth t = testing::elliptical_orbit();
  const Features f = analyze(t);
  EXPECT_FALSE(f.dormant);
  EXPECT_LT(std::abs(f.sine.frequency_hz - t.frequency_hz),
            5.0 * testing::frequency_crlb_std_hz(t));
  EXPECT_TRUE(f.phi_g_valid);
  EXPECT_NEAR(f.phi_g_deg, t.phi_g_deg, 0.5);
  // PC amplitudes by VP: var(Â) ≥ 2σ²/N → σ_A ≈ 0.031 m/s²; 5 σ.
  EXPECT_NEAR(f.pc_amplitude[0], t.semi_major, 5 * 0.032);
  EXPECT_NEAR(f.pc_amplitude[1], t.semi_minor, 5 * 0.032);
  EXPECT_NEAR(f.pc_amplitude_std[0], std::sqrt(2.0 / 2048.0), 0.01);
  EXPECT_EQ(f.trimmed_periods, 15.0);
  EXPECT_EQ(f.trimmed_samples, std::llround(15.0 * 2048.0 / 15.37));
  // Gravity from whole periods: the oscillation averages out exactly, leaving noise σ/√n.
  EXPECT_NEAR(f.gravity.x(), 9.81, 5.0 / std::sqrt(1999.0));
  EXPECT_TRUE(f.pdf[0].valid);
  EXPECT_TRUE(f.efd.valid);
  EXPECT_TRUE(std::isfinite(f.spectral[0].a_max));
  EXPECT_TRUE(std::isfinite(f.axis[0].iso_velocity_rms_mm_s));
}

TEST(Analyzer, BadFramesAreRefusedAndLeaveNothingAvailable) {
  Analyzer analyzer;
  Features f;
  Frame frame = testing::make_frame(testing::linear_orbit(), 1);
  ASSERT_EQ(analyzer.analyze(frame, f), AnalysisStatus::ok);
  Frame bad = frame;
  bad.samples(1, 100) = NAN;
  EXPECT_EQ(analyzer.analyze(bad, f), AnalysisStatus::non_finite);
  EXPECT_TRUE(f.dormant);
  EXPECT_TRUE(std::isnan(f.sine.frequency_hz));
  bad = frame;
  bad.sample_rate_hz = 0.0;
  EXPECT_EQ(analyzer.analyze(bad, f), AnalysisStatus::bad_sample_rate);
  bad.samples.resize(3, 10);
  bad.sample_rate_hz = 2048.0;
  EXPECT_EQ(analyzer.analyze(bad, f), AnalysisStatus::too_short);
  bad.samples = Samples::Zero(3, 9000);
  EXPECT_EQ(analyzer.analyze(bad, f), AnalysisStatus::too_long);
}

}  // namespace
}  // namespace orbitmon::core
