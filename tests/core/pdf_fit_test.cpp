// Statistical PDF method, eq. (33)-(36): the model CDF against brute-force integration, and the
// fit on synthetic principal components (sine at an off-bin frequency + white Gaussian noise).
#include "orbitmon/core/pdf_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <vector>

namespace orbitmon::core {
namespace {

constexpr double kPi = std::numbers::pi;

// Reference CDF: (1/π)∫_0^π Φ((x - μ - R cos θ)/σ) dθ by the N-point midpoint rule. The
// integrand is smooth and (extended evenly) 2π-periodic, so the rule converges exponentially
// once N ≫ R/σ (error ~ exp(-(Nσ/R)²/2)); N = max(4000, 200 R/σ) is exact to rounding.
double brute_force_cdf(double x, double R, double sigma, double mu) {
  const int kN = std::max(4000, static_cast<int>(std::ceil(200.0 * R / sigma)));
  double sum = 0.0;
  for (int k = 0; k < kN; ++k) {
    const double theta = kPi * (k + 0.5) / kN;
    sum += 0.5 * std::erfc(-(x - mu - R * std::cos(theta)) / (sigma * std::numbers::sqrt2));
  }
  return sum / kN;
}

// n samples of R cos(2π f t + φ) + N(0, σ²) at fs; φ uniform from the seed. 15.37 Hz at
// 2048 Hz for 2048 samples is deliberately not a whole number of periods.
std::vector<double> sine_plus_noise(double R, double sigma, std::uint64_t seed,
                                    std::size_t n = 2048, double f = 15.37, double fs = 2048.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  const double phi = phase(rng);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = R * std::cos(2.0 * kPi * f * static_cast<double>(k) / fs + phi) + sigma * noise(rng);
  }
  return x;
}

PdfFit fit_sample(PdfFitter& fitter, const std::vector<double>& x) {
  return fitter.fit(x.data(), x.size());
}

// ---- The model CDF ----

// The error budget is 1e-5 absolute (the histogram's Poisson noise is ~1e-3 per bin at
// n ≈ 2000); the implementation reaches ≈ 2e-6. The grid covers every numerical regime
// (pure-edge quadrature, interior expansion, series for σ ≥ 0.3 R) and their boundaries,
// with extra points within ±6σ of ±R where the arcsine is singular.
TEST(PdfCdf, MatchesBruteForceIntegrationFromSigmaOverR001To10) {
  const double R = 3.7;
  const double mu = -1.2;
  std::vector<double> ratios;
  for (double r = 0.01; r < 10.0001; r *= 1.6) ratios.push_back(r);
  for (double r : {0.1999, 0.2001, 0.2999, 0.3001, 0.5, 1.0}) ratios.push_back(r);
  double worst = 0.0;
  for (const double ratio : ratios) {
    const double sigma = ratio * R;
    const double span = R + 7.0 * sigma;
    std::vector<double> xs;
    for (int i = 0; i <= 100; ++i) xs.push_back(mu - span + 2.0 * span * i / 100.0);
    for (int i = 0; i <= 40; ++i) {
      const double d = -6.0 * sigma + 12.0 * sigma * i / 40.0;
      xs.push_back(mu + R + d);
      xs.push_back(mu - R - d);
    }
    for (const double x : xs) {
      const double err =
          std::abs(arcsine_gauss_cdf(x, R, sigma, mu) - brute_force_cdf(x, R, sigma, mu));
      worst = std::max(worst, err);
      ASSERT_LT(err, 1e-5) << "sigma/R=" << ratio << " x=" << x;
    }
  }
  RecordProperty("worst_abs_error", std::to_string(worst));
}

TEST(PdfCdf, LimitsAreExact) {
  const double R = 2.0;
  // σ = 0: the arcsine CDF ½ + asin(x/R)/π, 0 and 1 outside [-R, R].
  for (double x : {-3.0, -2.0, -1.999, -1.0, 0.0, 0.3, 1.5, 1.9999, 2.0, 5.0}) {
    const double expected = x <= -R ? 0.0 : x >= R ? 1.0 : 0.5 + std::asin(x / R) / kPi;
    // (1e-13: the shift by μ rounds x, and asin is steep near ±1.)
    EXPECT_NEAR(arcsine_gauss_cdf(x + 0.5, R, 0.0, 0.5), expected, 1e-13) << x;
  }
  // R = 0: the Gaussian CDF.
  for (double x : {-9.0, -2.0, -0.1, 0.0, 0.7, 3.0}) {
    EXPECT_NEAR(arcsine_gauss_cdf(x, 0.0, 1.5, 0.25),
                0.5 * std::erfc(-(x - 0.25) / (1.5 * std::sqrt(2.0))), 1e-15)
        << x;
  }
  // Both zero: a point mass at μ.
  EXPECT_EQ(arcsine_gauss_cdf(0.99, 0.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(arcsine_gauss_cdf(1.0, 0.0, 0.0, 1.0), 1.0);
  // Invalid parameters.
  EXPECT_TRUE(std::isnan(arcsine_gauss_cdf(0.0, -1.0, 1.0, 0.0)));
  EXPECT_TRUE(std::isnan(arcsine_gauss_cdf(0.0, 1.0, -1.0, 0.0)));
  EXPECT_TRUE(std::isnan(arcsine_gauss_cdf(0.0, 1.0, NAN, 0.0)));
  EXPECT_TRUE(std::isnan(arcsine_gauss_cdf(0.0, INFINITY, 1.0, 0.0)));
  EXPECT_TRUE(std::isnan(arcsine_gauss_cdf(NAN, 1.0, 1.0, 0.0)));
  // Infinite x is fine.
  EXPECT_EQ(arcsine_gauss_cdf(INFINITY, 1.0, 0.1, 0.0), 1.0);
  EXPECT_EQ(arcsine_gauss_cdf(-INFINITY, 1.0, 0.1, 0.0), 0.0);
}

// A CDF: non-decreasing, in [0, 1], symmetric about μ; and a tiny σ approaches the arcsine.
TEST(PdfCdf, IsMonotoneAndSymmetric) {
  for (double ratio : {1e-6, 0.003, 0.05, 0.15, 0.25, 0.35, 2.0}) {
    const double R = 1.0;
    const double sigma = ratio * R;
    const double span = R + 8.0 * sigma;
    double prev = 0.0;
    for (int i = 0; i <= 4000; ++i) {
      const double x = -span + 2.0 * span * i / 4000.0;
      const double c = arcsine_gauss_cdf(x, R, sigma, 0.0);
      ASSERT_GE(c, prev - 1e-6) << "ratio=" << ratio << " x=" << x;  // within the error budget
      ASSERT_GE(c, 0.0);
      ASSERT_LE(c, 1.0);
      EXPECT_NEAR(c + arcsine_gauss_cdf(-x, R, sigma, 0.0), 1.0, 1e-12);
      prev = c;
    }
  }
  // σ/R = 1e-6: away from the edges (≫ σ) the convolution is the arcsine to O(σ²).
  for (double x : {-0.9, -0.5, 0.0, 0.2, 0.99}) {
    EXPECT_NEAR(arcsine_gauss_cdf(x, 1.0, 1e-6, 0.0), 0.5 + std::asin(x) / kPi, 1e-9);
  }
}

// ---- The fit ----

// The paper's Table 3 magnitudes with σ/R ≤ 0.1. Monte Carlo over 200 seeds of this exact
// signal gives a relative sd of R̂ of 0.25 % (40/1.25), 0.5 % (40/3), 0.6 % (21.5/2) and
// 0.43 % (29/1.6), with no bias above 0.05 %: the 2 % bound is ≥ 3.2 sd in the worst case.
TEST(PdfFit, AmplitudeWithinTwoPercentWhenNoiseIsSmall) {
  struct Case {
    double R;
    double sigma;
  };
  PdfFitter fitter(AnalysisConfig{});
  for (const Case c : {Case{40.0, 1.25}, Case{40.0, 3.0}, Case{21.5, 2.0}, Case{29.0, 1.6}}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const std::vector<double> x = sine_plus_noise(c.R, c.sigma, seed);
      const PdfFit f = fit_sample(fitter, x);
      ASSERT_TRUE(f.valid);
      EXPECT_NEAR(f.amplitude_R, c.R, 0.02 * c.R)
          << "R=" << c.R << " sigma=" << c.sigma << " seed=" << seed;
      EXPECT_TRUE(f.identifiable) << "sigma/R fitted " << f.sigma / f.amplitude_R;
      // μ: the mean of 15.37 periods of the sine is up to R/(π·15.37), plus 5 sd of the noise
      // mean.
      EXPECT_LT(std::abs(f.mu), c.R / (kPi * 15.37) + 5.0 * c.sigma / std::sqrt(2048.0));
      EXPECT_GT(f.sigma, 0.0);
      EXPECT_TRUE(std::isfinite(f.l1_residual));
    }
  }
}

// The minimiser really minimises: the L1 at the reported optimum is not above the L1 at the
// true parameters (μ = 0), up to the optimiser's stated resolution of the objective, 0.3/n.
// And the reported residual is the objective at the reported parameters.
TEST(PdfFit, OptimumIsNotWorseThanTheTruth) {
  struct Case {
    double R;
    double sigma;
  };
  PdfFitter fitter(AnalysisConfig{});
  const double f_resolution = 0.3 / 2048.0;
  for (const Case c : {Case{40.0, 1.25}, Case{40.0, 3.0}, Case{21.5, 2.0}, Case{29.0, 1.6},
                       Case{21.4, 3.0}, Case{10.0, 6.0}, Case{0.1, 1.3}, Case{0.0, 1.0}}) {
    for (std::uint64_t seed = 11; seed <= 15; ++seed) {
      const std::vector<double> x = sine_plus_noise(c.R, c.sigma, seed);
      const PdfFit f = fit_sample(fitter, x);
      ASSERT_TRUE(f.valid);
      const double at_truth = fitter.residual(c.R, c.sigma, 0.0);
      EXPECT_LE(f.l1_residual, at_truth + f_resolution)
          << "R=" << c.R << " sigma=" << c.sigma << " seed=" << seed;
      EXPECT_DOUBLE_EQ(f.l1_residual, fitter.residual(f.amplitude_R, f.sigma, f.mu));
      EXPECT_LE(fitter.evaluations(), AnalysisConfig{}.pdf_max_evaluations);
    }
  }
}

// The paper's linear-orbit p2 (R = 0.1, σ = 1.3) and a component with σ/R = 0.65, just above
// the 0.5 threshold: R and σ trade off, the flag must be clear. Monte Carlo (300 seeds): at
// σ/R = 0.65 the fitted ratio is 0.66 ± 0.09 with minimum 0.50, no seed flagged identifiable
// (the spread is the trade-off itself). Positive control at σ/R = 0.35: fitted 0.35 ± 0.02,
// so 0.5 is 7 sd away and all seeds are identifiable.
TEST(PdfFit, IdentifiabilityFlag) {
  PdfFitter fitter(AnalysisConfig{});
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const PdfFit lin = fit_sample(fitter, sine_plus_noise(0.1, 1.3, seed));
    ASSERT_TRUE(lin.valid);
    EXPECT_FALSE(lin.identifiable) << "seed " << seed;

    const PdfFit above = fit_sample(fitter, sine_plus_noise(10.0, 6.5, seed));
    ASSERT_TRUE(above.valid);
    EXPECT_FALSE(above.identifiable)
        << "seed " << seed << " ratio " << above.sigma / above.amplitude_R;

    const PdfFit below = fit_sample(fitter, sine_plus_noise(10.0, 3.5, seed));
    ASSERT_TRUE(below.valid);
    EXPECT_TRUE(below.identifiable)
        << "seed " << seed << " ratio " << below.sigma / below.amplitude_R;
    EXPECT_NEAR(below.amplitude_R, 10.0, 0.08 * 10.0);  // MC sd 1.9 % here: 8 % = 4.2 sd
  }
  // The flag is exactly the configured threshold on the fitted values.
  AnalysisConfig strict;
  strict.pdf_identifiability_sigma_over_R = 0.3;
  PdfFitter strict_fitter(strict);
  const PdfFit s = fit_sample(strict_fitter, sine_plus_noise(10.0, 3.5, 1));
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.identifiable, s.sigma <= 0.3 * s.amplitude_R);
}

// Pure noise. An arcsine of amplitude R under N(0, σ²) differs from a Gaussian first in the
// 4th cumulant, -(3/8) R⁴; the sample excess kurtosis has sd √(24/n) = 0.108 at n = 2048, so
// amplitudes with (3/8)(R/σ)⁴ < 4 · 0.108, i.e. R < 1.04 σ, cannot be told from noise: that is
// the "small R" bound. The model's standard deviation √(σ̂² + R̂²/2) is pinned by the width of
// the histogram: Monte Carlo sd 2.1 % (the sample sd alone has 1/√(2n) = 1.6 %), bound 10 %.
// Together these put σ̂ in [0.6, 1.1] σ.
TEST(PdfFit, PureNoiseGivesSmallAmplitudeAndTheNoiseSigma) {
  PdfFitter fitter(AnalysisConfig{});
  for (double sigma : {1.0, 2.5}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const PdfFit f = fit_sample(fitter, sine_plus_noise(0.0, sigma, seed));
      ASSERT_TRUE(f.valid);
      EXPECT_LT(f.amplitude_R, 1.04 * sigma) << "seed " << seed;
      EXPECT_FALSE(f.identifiable);
      const double model_sd = std::sqrt(f.sigma * f.sigma + 0.5 * f.amplitude_R * f.amplitude_R);
      EXPECT_NEAR(model_sd, sigma, 0.10 * sigma) << "seed " << seed;
      EXPECT_GT(f.sigma, 0.6 * sigma);
      EXPECT_LT(f.sigma, 1.1 * sigma);
    }
  }
}

void expect_refused(const PdfFit& f) {
  EXPECT_FALSE(f.valid);
  EXPECT_FALSE(f.identifiable);
  EXPECT_TRUE(std::isnan(f.amplitude_R));
  EXPECT_TRUE(std::isnan(f.sigma));
  EXPECT_TRUE(std::isnan(f.mu));
  EXPECT_TRUE(std::isnan(f.l1_residual));
}

TEST(PdfFit, BadInputIsInvalidNotACrash) {
  AnalysisConfig cfg;
  cfg.max_samples = 4096;
  PdfFitter fitter(cfg);
  std::vector<double> x = sine_plus_noise(5.0, 1.0, 3);

  expect_refused(fitter.fit(nullptr, 100));
  expect_refused(fitter.fit(x.data(), 0));
  expect_refused(fitter.fit(x.data(), PdfFitter::kMinSamples - 1));
  EXPECT_TRUE(fitter.histogram().empty());
  EXPECT_TRUE(std::isnan(fitter.residual(5.0, 1.0, 0.0)));

  const std::vector<double> too_long(cfg.max_samples + 1, 1.0);
  expect_refused(fitter.fit(too_long.data(), too_long.size()));

  const std::vector<double> constant(500, 9.81);
  expect_refused(fitter.fit(constant.data(), constant.size()));

  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    std::vector<double> y = x;
    y[777] = bad;
    expect_refused(fitter.fit(y.data(), y.size()));
  }
  // Values so large that the 4th moment overflows.
  std::vector<double> huge = x;
  for (double& v : huge) v *= 1e80;
  expect_refused(fitter.fit(huge.data(), huge.size()));

  // The fitter recovers after refusals.
  const PdfFit ok = fitter.fit(x.data(), x.size());
  EXPECT_TRUE(ok.valid);
  EXPECT_NEAR(ok.amplitude_R, 5.0, 0.15);
}

TEST(PdfFit, HistogramBinsAndRange) {
  EXPECT_EQ(PdfFitter::automatic_bins(32), 16u);
  EXPECT_EQ(PdfFitter::automatic_bins(2048), 26u);  // ⌈2 · 2048^(1/3)⌉ = ⌈25.4⌉
  EXPECT_EQ(PdfFitter::automatic_bins(8192), 41u);
  EXPECT_EQ(PdfFitter::automatic_bins(1000000), 64u);

  const std::vector<double> x = sine_plus_noise(21.5, 2.0, 5);
  PdfFitter fitter(AnalysisConfig{});
  ASSERT_TRUE(fit_sample(fitter, x).valid);
  ASSERT_EQ(fitter.histogram().size(), 26u);
  EXPECT_EQ(fitter.histogram_low(), *std::min_element(x.begin(), x.end()));
  EXPECT_EQ(fitter.histogram_high(), *std::max_element(x.begin(), x.end()));
  double total = 0.0;
  for (double p : fitter.histogram()) total += p;
  EXPECT_NEAR(total, 1.0, 1e-12);

  AnalysisConfig fixed;
  fixed.pdf_bins = 40;
  PdfFitter fixed_fitter(fixed);
  const PdfFit f = fit_sample(fixed_fitter, x);
  ASSERT_TRUE(f.valid);
  EXPECT_EQ(fixed_fitter.histogram().size(), 40u);
  EXPECT_NEAR(f.amplitude_R, 21.5, 0.02 * 21.5);
}

// residual() is the L1 distance (36) of the model and the histogram as distributions: bins
// plus the model mass outside [min, max]; computed independently here from the public CDF, in
// every numerical regime (the fitter evaluates the series in batches, the CDF one by one).
TEST(PdfFit, ResidualIsTheL1DistanceOfTheTwoDistributions) {
  const std::vector<double> x = sine_plus_noise(20.0, 2.0, 9);
  PdfFitter fitter(AnalysisConfig{});
  ASSERT_TRUE(fit_sample(fitter, x).valid);
  const std::span<const double> p = fitter.histogram();
  const double lo = fitter.histogram_low();
  const double hi = fitter.histogram_high();
  struct Params {
    double R;
    double sigma;
    double mu;
  };
  for (const Params q : {Params{20.0, 0.6, 0.1}, Params{20.0, 2.4, -0.3}, Params{20.0, 5.0, 0.0},
                         Params{19.0, 20.0, 1.0}, Params{0.0, 10.0, 0.0}, Params{21.0, 0.0, 0.2},
                         Params{40.0, 1.0, 15.0}}) {
    const std::size_t bins = p.size();
    double prev = arcsine_gauss_cdf(lo, q.R, q.sigma, q.mu);
    double expected = prev;
    for (std::size_t j = 1; j <= bins; ++j) {
      const double e = j == bins ? hi : lo + (hi - lo) / static_cast<double>(bins) * j;
      const double c = arcsine_gauss_cdf(e, q.R, q.sigma, q.mu);
      expected += std::abs(c - prev - p[j - 1]);
      prev = c;
    }
    expected += 1.0 - prev;
    EXPECT_NEAR(fitter.residual(q.R, q.sigma, q.mu), expected, 1e-12)
        << "R=" << q.R << " sigma=" << q.sigma;
    // R and σ enter by absolute value.
    EXPECT_EQ(fitter.residual(-q.R, -q.sigma, q.mu), fitter.residual(q.R, q.sigma, q.mu));
    EXPECT_LE(fitter.residual(q.R, q.sigma, q.mu), 2.0);
  }
}

// Scaling the data by a power of two scales every intermediate exactly, so R̂, σ̂, μ̂ scale
// and the L1 residual (dimensionless) is unchanged.
TEST(PdfFit, EquivariantUnderExactScaling) {
  std::vector<double> x = sine_plus_noise(29.0, 1.6, 8);
  PdfFitter fitter(AnalysisConfig{});
  const PdfFit a = fit_sample(fitter, x);
  for (double& v : x) v *= 0.25;
  const PdfFit b = fit_sample(fitter, x);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_NEAR(b.amplitude_R, 0.25 * a.amplitude_R, 1e-12 * a.amplitude_R);
  EXPECT_NEAR(b.sigma, 0.25 * a.sigma, 1e-12 * a.amplitude_R);
  EXPECT_NEAR(b.mu, 0.25 * a.mu, 1e-12 * a.amplitude_R);
  EXPECT_NEAR(b.l1_residual, a.l1_residual, 1e-12);
}

}  // namespace
}  // namespace orbitmon::core
