// SpectralAnalyzer: eq. (29)-(32) peak features and the per-axis statistics / ISO 10816 velocity.
//
// All test signals are built here: sines at off-bin frequencies, fs = 2048 Hz, 2048 samples
// (1 Hz bins), optional white Gaussian noise from fixed std::mt19937_64 seeds.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "orbitmon/core/analysis_config.hpp"
#include "orbitmon/core/spectral.hpp"

namespace orbitmon::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 2048.0;
constexpr std::size_t kN = 2048;

struct Tone {
  double amplitude;  // m/s²
  double freq_hz;
  double phase_rad;
};

std::vector<double> make_signal(std::size_t n, double fs, double dc,
                                std::initializer_list<Tone> tones, double noise_std = 0.0,
                                std::uint64_t seed = 1) {
  std::vector<double> x(n, dc);
  for (const Tone& t : tones) {
    for (std::size_t k = 0; k < n; ++k) {
      x[k] +=
          t.amplitude * std::cos(2.0 * kPi * t.freq_hz * static_cast<double>(k) / fs + t.phase_rad);
    }
  }
  if (noise_std > 0.0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, noise_std);
    for (double& v : x) v += gauss(rng);
  }
  return x;
}

// Envelope of the Hann window's spectral sidelobes relative to its main-lobe peak:
// |W(ν)|/|W(0)| = |sinc ν / (1 − ν²)| ≤ 1 / (π ν (ν² − 1)) for ν > 1 bin.
double hann_sidelobe_envelope(double nu) {
  return 1.0 / (kPi * nu * (nu * nu - 1.0));
}

// RMS velocity of a sine, mm/s.
double sine_velocity_rms_mm_s(double a, double f) {
  return a / (2.0 * kPi * f) / std::sqrt(2.0) * 1e3;
}

// ------------------------------------------------------------------------------------------
// peak()
// ------------------------------------------------------------------------------------------

// Noise-free, the Hann interpolation (ratio of the larger neighbour, scalloping-corrected gain)
// is exact for a lone complex exponential. For a real sine the only error left is the
// negative-frequency image, 2 f0 bins away, whose Hann sidelobe adds at most
// ε = L(2 f0) = 1 / (π·2f0·((2f0)² − 1)) of the peak to each of the three bins used
// (the finite-N Dirichlet correction, ~(π·1.5/N)²/6 ≈ 1e-7 relative, cancels in the ratio).
// First-order propagation: the amplitude error is ≤ ε (the gain correction is flat in δ to
// first order where the neighbour ratio is most sensitive), and the offset error is
// ≤ dδ/dα · (1 + α) · ε / g(δ) ≤ 2ε bins. Measured maxima over 200 phases (per frequency):
//   f0 [Hz]   15.10   15.25   15.37   15.50   15.75   47.8    (L(2 f0) ≈ 1.1e-5 / 3.6e-7)
//   |Δa|/a    0.24ε   0.35ε   0.26ε   0.06ε   0.29ε   0.31ε   (≤ 3.9e-6 at 15 Hz, 1.1e-7 at 47.8)
//   |Δf|      0.56ε   1.25ε   1.61ε   1.77ε   1.33ε   1.10ε   bins
// so the bounds below (ε for the amplitude, 2ε bins for the frequency) hold with margin and are
// still ~1e-5: any systematic error (wrong window sum, no scalloping correction — up to 15 % at
// δ = ½ — or an off-by-one bin) fails them by orders of magnitude.
TEST(SpectralPeak, OffBinSinesAmplitudeAndFrequencyWithinHannInterpolationResidual) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const double amplitude = 40.0;
  for (const double f0 : {15.0, 15.25, 15.5, 15.37, 15.75, 47.8}) {
    for (const double phase : {0.0, 0.3, 1.7, 4.0}) {
      const auto x = make_signal(kN, kFs, 9.81, {{amplitude, f0, phase}});
      const SpectralPeak p = analyzer.peak(x.data(), kN, kFs);
      const double eps = hann_sidelobe_envelope(2.0 * f0);  // 1 Hz bins
      EXPECT_NEAR(p.a_max / amplitude, 1.0, eps) << "f0 = " << f0 << " phase = " << phase;
      EXPECT_NEAR(p.f_max_hz, f0, 2.0 * eps) << "f0 = " << f0 << " phase = " << phase;
    }
  }
}

// Eq. (31)-(32) from the true a and f: v = a/(2πf) in mm/s, s = v/(πf) in µm (peak-to-peak).
// The estimates differ from the truth by ≤ 1e-5 relative (test above); 1 % (the brief's
// requirement) is a units / factor-of-2π check.
TEST(SpectralPeak, VelocityAndDisplacementFollowEquations31And32) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  for (const double f0 : {15.37, 47.8}) {
    const double a = 40.0;
    const auto x = make_signal(kN, kFs, 0.0, {{a, f0, 0.3}});
    const SpectralPeak p = analyzer.peak(x.data(), kN, kFs);
    const double v_true_mm_s = a / (2.0 * kPi * f0) * 1e3;
    const double s_true_um = a / (2.0 * kPi * kPi * f0 * f0) * 1e6;
    EXPECT_NEAR(p.v_max_mm_s / v_true_mm_s, 1.0, 0.01) << f0;
    EXPECT_NEAR(p.s_max_um / s_true_um, 1.0, 0.01) << f0;
    // Internal consistency, exact up to rounding.
    EXPECT_NEAR(p.v_max_mm_s, p.a_max / (2.0 * kPi * p.f_max_hz) * 1e3, 1e-9 * v_true_mm_s);
    EXPECT_NEAR(p.s_max_um, p.v_max_mm_s * 1e-3 / (kPi * p.f_max_hz) * 1e6, 1e-9 * s_true_um);
  }
  // 40 m/s² at 15.37 Hz: v = 414.2 mm/s, s = 8.58 mm peak-to-peak (sanity of the magnitudes).
  const auto x = make_signal(kN, kFs, 0.0, {{40.0, 15.37, 0.0}});
  const SpectralPeak p = analyzer.peak(x.data(), kN, kFs);
  EXPECT_NEAR(p.v_max_mm_s, 414.19, 0.05);
  EXPECT_NEAR(p.s_max_um, 8578.1, 1.0);
}

// With white noise σ the Hann-window amplitude estimate has std ≈ σ·√(2Σw²)/Σw / g(δ)
// = σ·√(3/N)/g(δ) ≤ 0.038/0.85 = 0.045 m/s² (N = 2048, g(½) = 0.85); 5 of those bound the
// error (plus the deterministic residual, negligible). The frequency std from the same
// perturbation is ≲ 2·(σ√(3/N)/A)/g bins ≈ 2e-3 bins at A = 40: 0.02 bins is > 5 σ.
TEST(SpectralPeak, NoisyOffBinSine) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const double sigma = 1.0;
  const double a_tol = 5.0 * sigma * std::sqrt(3.0 / static_cast<double>(kN)) / 0.85;
  for (std::uint64_t seed = 11; seed < 16; ++seed) {
    const auto x = make_signal(kN, kFs, 9.81, {{40.0, 15.37, 0.3}}, sigma, seed);
    const SpectralPeak p = analyzer.peak(x.data(), kN, kFs);
    EXPECT_NEAR(p.a_max, 40.0, a_tol) << seed;
    EXPECT_NEAR(p.f_max_hz, 15.37, 0.02) << seed;
  }
}

// A component below min_frequency_hz (2 Hz) is ignored even when its Hann skirt is the largest
// bin inside the band (0.7 Hz, 100 m/s²: bin 2 holds ≈ 29 m/s² of skirt vs 10 m/s² for the real
// peak): only local maxima qualify.
TEST(SpectralPeak, IgnoresComponentsBelowMinFrequency) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const auto x = make_signal(kN, kFs, 0.0, {{100.0, 0.7, 0.2}, {10.0, 15.37, 1.0}});
  const SpectralPeak p = analyzer.peak(x.data(), kN, kFs);
  EXPECT_NEAR(p.f_max_hz, 15.37, 0.01);
  // The 0.7 Hz sidelobe at 14.7 bins, L(14.7) ≈ 1e-4 of 100 m/s² (and its image), perturbs the
  // 10 m/s² peak by ≲ 0.3 %.
  EXPECT_NEAR(p.a_max, 10.0, 0.05);
}

TEST(SpectralPeak, NoValidPeakGivesNaN) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const auto expect_nan = [](const SpectralPeak& p, const char* what) {
    EXPECT_TRUE(std::isnan(p.a_max)) << what;
    EXPECT_TRUE(std::isnan(p.f_max_hz)) << what;
    EXPECT_TRUE(std::isnan(p.v_max_mm_s)) << what;
    EXPECT_TRUE(std::isnan(p.s_max_um)) << what;
  };
  const std::vector<double> constant(kN, 9.81);
  expect_nan(analyzer.peak(constant.data(), kN, kFs), "constant");
  const std::vector<double> zeros(kN, 0.0);
  expect_nan(analyzer.peak(zeros.data(), kN, kFs), "zeros");
  auto x = make_signal(kN, kFs, 0.0, {{40.0, 15.37, 0.0}});
  expect_nan(analyzer.peak(x.data(), 4, kFs), "n too small");
  expect_nan(analyzer.peak(x.data(), kN, 0.0), "fs = 0");
  expect_nan(analyzer.peak(x.data(), kN, std::numeric_limits<double>::quiet_NaN()), "fs NaN");
  expect_nan(analyzer.peak(nullptr, kN, kFs), "null");
  const auto too_long = make_signal(AnalysisConfig{}.max_samples + 2, kFs, 0.0, {{1.0, 15.0, 0.0}});
  expect_nan(analyzer.peak(too_long.data(), too_long.size(), kFs), "n > max_samples");
  x[100] = std::numeric_limits<double>::quiet_NaN();
  expect_nan(analyzer.peak(x.data(), kN, kFs), "NaN sample");
  x[100] = std::numeric_limits<double>::infinity();
  expect_nan(analyzer.peak(x.data(), kN, kFs), "inf sample");
  // ...and the analyzer still works afterwards.
  const auto good = make_signal(kN, kFs, 0.0, {{40.0, 15.37, 0.0}});
  EXPECT_NEAR(analyzer.peak(good.data(), kN, kFs).a_max, 40.0, 1e-3);
}

// ------------------------------------------------------------------------------------------
// axis_statistics(): ISO 10816 band velocity
// ------------------------------------------------------------------------------------------

// Pure sine A at f0: the true RMS velocity is A/(2π f0 √2). The implementation weights each bin
// of the Hann main lobe by 1/f_k² instead of 1/f0²; with the lobe's spectral variance 1/3 bin²
// the mean square is biased by +1/f0² and the RMS by ≈ +1/(2 f0²) (f0 in bins; see spectral.cpp),
// next term 5/(6 f0⁴). Measured: +0.2126 % at 15.37 Hz (estimate 0.2117 %), +0.0219 % at 47.8 Hz
// (0.0219 %). Checked: within 1 % of the truth, and the error agrees with the estimate to 10 %
// of itself (the next-order term is < 1 % of it above 10 bins).
TEST(SpectralIsoVelocity, PureSineMatchesTruthAndDocumentedBias) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const double a = 40.0;
  struct Case {
    std::size_t n;
    double f0;
  };
  // 2048 samples (1 Hz bins), a non-power-of-two 2000 (1.024 Hz bins) and an odd length.
  for (const Case c :
       {Case{kN, 15.37}, Case{kN, 47.8}, Case{2000, 15.37}, Case{2047, 47.8}, Case{kN, 123.45}}) {
    for (const double phase : {0.0, 1.1}) {
      const auto x = make_signal(c.n, kFs, 9.81, {{a, c.f0, phase}});
      const AxisStatistics st = analyzer.axis_statistics(x.data(), c.n, c.n, kFs);
      const double truth = sine_velocity_rms_mm_s(a, c.f0);
      const double rel = st.iso_velocity_rms_mm_s / truth - 1.0;
      EXPECT_NEAR(rel, 0.0, 0.01) << c.n << " " << c.f0;
      const double f0_bins = c.f0 / (kFs / static_cast<double>(c.n));
      const double predicted = 1.0 / (2.0 * f0_bins * f0_bins);
      EXPECT_NEAR(rel, predicted, 0.1 * predicted) << c.n << " " << c.f0;
    }
  }
}

// Below the 10 Hz band edge a sine contributes only its Hann sidelobes. On-bin (5 Hz, 7 Hz)
// the periodic Hann spectrum has exactly three non-zero bins (4..6, 6..8), so nothing is left
// but rounding. Off-bin (5.37 Hz), the leakage into bins k ≥ 10 is
// v² = Σ_k (A g(k − f0) / (2π f_k))² / 3 with g the Hann sidelobe (Σw = N/2, Σw² = 3N/8);
// that is 0.159 % of the sine's unfiltered 838 mm/s, measured 0.164 % (the negative-frequency
// image adds a few %): checked against 1.25 × the prediction.
TEST(SpectralIsoVelocity, SineBelowBandContributesAlmostNothing) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const double a = 40.0;
  for (const double f0 : {5.0, 7.0}) {
    const auto x = make_signal(kN, kFs, 9.81, {{a, f0, 0.4}});
    const AxisStatistics st = analyzer.axis_statistics(x.data(), kN, kN, kFs);
    EXPECT_LT(st.iso_velocity_rms_mm_s, 1e-9 * sine_velocity_rms_mm_s(a, f0)) << f0;
  }
  {
    const double f0 = 5.37;
    const auto x = make_signal(kN, kFs, 9.81, {{a, f0, 0.4}});
    const AxisStatistics st = analyzer.axis_statistics(x.data(), kN, kN, kFs);
    double pred_ms = 0.0;
    for (int k = 10; k <= 1000; ++k) {
      const double nu = k - f0;
      const double g = std::sin(kPi * nu) / (kPi * nu) / (1.0 - nu * nu);
      const double v = a * g / (2.0 * kPi * k);
      pred_ms += v * v / 3.0;
    }
    const double pred_mm_s = std::sqrt(pred_ms) * 1e3;
    EXPECT_LT(st.iso_velocity_rms_mm_s, 1.25 * pred_mm_s);
    EXPECT_LT(st.iso_velocity_rms_mm_s, 0.005 * sine_velocity_rms_mm_s(a, f0));
  }
  // Mixed with an in-band sine, the 5 Hz sine leaves the band velocity unchanged (to rounding),
  // and the off-bin 5.37 Hz one by < 0.1 % (its sidelobes at ≈ 10 bins, g ≈ 3e-4, beat with
  // the 15.37 Hz lobe: cross term ≲ 2·g·(A/A) ≈ 6e-4 of the mean square).
  const double v_alone = [&] {
    const auto x = make_signal(kN, kFs, 0.0, {{a, 15.37, 0.0}});
    return analyzer.axis_statistics(x.data(), kN, kN, kFs).iso_velocity_rms_mm_s;
  }();
  {
    const auto x = make_signal(kN, kFs, 0.0, {{a, 15.37, 0.0}, {a, 5.0, 0.4}});
    EXPECT_NEAR(analyzer.axis_statistics(x.data(), kN, kN, kFs).iso_velocity_rms_mm_s / v_alone,
                1.0, 1e-9);
  }
  {
    const auto x = make_signal(kN, kFs, 0.0, {{a, 15.37, 0.0}, {a, 5.37, 0.4}});
    EXPECT_NEAR(analyzer.axis_statistics(x.data(), kN, kN, kFs).iso_velocity_rms_mm_s / v_alone,
                1.0, 1e-3);
  }
}

// The upper band edge is clipped at Nyquist: at fs = 1024 Hz (band 10..512 Hz) a 400 Hz sine is
// inside the band and measured like any other (bias 1/(2·400²) is negligible).
TEST(SpectralIsoVelocity, UpperEdgeClippedAtNyquist) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const double fs = 1024.0;
  const auto x = make_signal(1024, fs, 0.0, {{40.0, 400.3, 0.0}});
  const AxisStatistics st = analyzer.axis_statistics(x.data(), 1024, 1024, fs);
  EXPECT_NEAR(st.iso_velocity_rms_mm_s / sine_velocity_rms_mm_s(40.0, 400.3), 1.0, 1e-3);
  // At fs = 4096 Hz (band 10..1000 Hz) a 1200 Hz sine is above the upper edge: only its
  // sidelobes below 1000 Hz (≥ 200 bins away, L ≈ 4e-8) remain.
  const double fs2 = 4096.0;
  const auto y = make_signal(4096, fs2, 0.0, {{40.0, 1200.3, 0.0}});
  EXPECT_LT(analyzer.axis_statistics(y.data(), 4096, 4096, fs2).iso_velocity_rms_mm_s,
            1e-4 * sine_velocity_rms_mm_s(40.0, 1200.3));
}

// ------------------------------------------------------------------------------------------
// axis_statistics(): time-domain moments
// ------------------------------------------------------------------------------------------

// Over K whole periods rounded to n samples, the sampled sums of cos(mθ) are bounded by
// |sin(m ε/2)| / |sin(m ω/2)| ≤ ½ with |ε| ≤ ω/2 the rounding of the period count (ω in
// rad/sample). Hence |dc − d| ≤ A/(2n), m2 = A²/2·(1 ± 1/(2n)) (RMS to ±1/(4n)),
// m4 = 3A⁴/8·(1 ± 0.83/n), kurtosis to ±(0.83 + 1)/n ≈ 2/n, and the sampled peak misses A by at
// most 1 − cos(ω/2), so the crest factor is within (1 − cos(ω/2)) + 1/n of √2.
// Measured (worst over 50 phases, n ≈ 2000): kurtosis 1.5e-4, crest 1.1e-4, RMS 7.5e-5 relative.
TEST(SpectralAxisStatistics, SineOverWholePeriods) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const double a = 40.0;
  const double d = 9.81;
  for (const double f0 : {15.37, 47.8, 3.6}) {
    for (const double phase : {0.0, 0.9, 2.5}) {
      const auto x = make_signal(kN, kFs, d, {{a, f0, phase}});
      const double periods = std::floor(f0 * static_cast<double>(kN) / kFs);
      const auto n_time = static_cast<std::size_t>(std::lround(periods * kFs / f0));
      const double n = static_cast<double>(n_time);
      const double omega = 2.0 * kPi * f0 / kFs;
      const AxisStatistics st = analyzer.axis_statistics(x.data(), n_time, kN, kFs);
      EXPECT_NEAR(st.dc, d, a / (2.0 * n)) << f0;
      EXPECT_NEAR(st.rms_acc / (a / std::sqrt(2.0)), 1.0, 1.0 / (4.0 * n)) << f0;
      EXPECT_NEAR(st.std_dev, st.rms_acc * std::sqrt(n / (n - 1.0)), 1e-12 * a) << f0;
      EXPECT_NEAR(st.peak_acc / a, 1.0, 1.0 - std::cos(omega / 2.0) + 1.0 / (2.0 * n)) << f0;
      EXPECT_NEAR(st.crest_factor / std::sqrt(2.0), 1.0, 1.0 - std::cos(omega / 2.0) + 1.0 / n)
          << f0;
      EXPECT_NEAR(st.kurtosis / 1.5, 1.0, 2.0 / n) << f0;
    }
  }
}

// Gaussian noise: the sample kurtosis has std ≈ √(24/n) (0.054 at n = 8192), the RMS
// σ/√(2n) (0.0078 σ), the mean σ/√n. 4 σ bounds for three fixed seeds. A sine (1.5) or uniform
// noise (1.8) would fail by > 20 σ.
TEST(SpectralAxisStatistics, GaussianNoiseKurtosisThree) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const std::size_t n = AnalysisConfig{}.max_samples;
  const double sigma = 2.0;
  const double dn = static_cast<double>(n);
  for (std::uint64_t seed : {101u, 202u, 303u}) {
    const auto x = make_signal(n, kFs, 9.81, {}, sigma, seed);
    const AxisStatistics st = analyzer.axis_statistics(x.data(), n, n, kFs);
    EXPECT_NEAR(st.kurtosis, 3.0, 4.0 * std::sqrt(24.0 / dn)) << seed;
    EXPECT_NEAR(st.rms_acc, sigma, 4.0 * sigma / std::sqrt(2.0 * dn)) << seed;
    EXPECT_NEAR(st.dc, 9.81, 4.0 * sigma / std::sqrt(dn)) << seed;
    EXPECT_GT(st.crest_factor, 3.0) << seed;  // max of 8192 normals is ≳ 3.3 σ
  }
}

TEST(SpectralAxisStatistics, ConstantAndInvalidInput) {
  SpectralAnalyzer analyzer{AnalysisConfig{}};
  const std::vector<double> constant(kN, 9.81);
  const AxisStatistics st = analyzer.axis_statistics(constant.data(), kN, kN, kFs);
  EXPECT_DOUBLE_EQ(st.dc, 9.81);
  EXPECT_NEAR(st.rms_acc, 0.0, 1e-12);
  EXPECT_NEAR(st.peak_acc, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(st.crest_factor));
  EXPECT_TRUE(std::isnan(st.kurtosis));
  EXPECT_NEAR(st.iso_velocity_rms_mm_s, 0.0, 1e-9);

  auto x = make_signal(kN, kFs, 0.0, {{40.0, 15.37, 0.0}});
  x[7] = std::numeric_limits<double>::quiet_NaN();
  const AxisStatistics bad = analyzer.axis_statistics(x.data(), kN, kN, kFs);
  EXPECT_TRUE(std::isnan(bad.dc));
  EXPECT_TRUE(std::isnan(bad.rms_acc));
  EXPECT_TRUE(std::isnan(bad.kurtosis));
  EXPECT_TRUE(std::isnan(bad.iso_velocity_rms_mm_s));

  const auto y = make_signal(kN, kFs, 0.0, {{40.0, 15.37, 0.0}});
  const AxisStatistics tiny = analyzer.axis_statistics(y.data(), 3, 3, kFs);
  EXPECT_TRUE(std::isnan(tiny.rms_acc));
  EXPECT_TRUE(std::isnan(tiny.iso_velocity_rms_mm_s));
  const AxisStatistics no_rate = analyzer.axis_statistics(y.data(), kN, kN, -1.0);
  EXPECT_TRUE(std::isnan(no_rate.iso_velocity_rms_mm_s));
  // The time domain needs no rate. Over 15.37 (not whole) periods, |Σ cos 2θ|/n ≤ 1/(n sin ω)
  // ≈ 1/(2π·15.37), so the RMS is within ½·1.04 % of A/√2.
  EXPECT_NEAR(no_rate.rms_acc / (40.0 / std::sqrt(2.0)), 1.0, 0.0055);
}

}  // namespace
}  // namespace orbitmon::core
