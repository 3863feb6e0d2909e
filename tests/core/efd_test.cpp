// first_harmonic_ellipse: least-squares first harmonic of a time-sampled (p1, p2) orbit.
//
// Orbits are built here: major axis A at angle φ in the (p1, p2) plane, minor axis B a quarter
// period behind, offsets (d1, d2), fs = 2048 Hz, 2048 samples, optional white Gaussian noise
// σ per component from fixed std::mt19937_64 seeds.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "orbitmon/core/efd.hpp"

namespace orbitmon::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 2048.0;
constexpr std::size_t kN = 2048;

struct Orbit {
  double semi_major;
  double semi_minor;
  double phi_deg;    // major axis from +p1 towards +p2
  double phase_rad;  // of the motion at k = 0
  double freq_hz;
  double d1 = 0.3;  // offsets the fit must absorb
  double d2 = -0.7;
};

struct Trajectory {
  std::vector<double> p1, p2;
};

Trajectory make_orbit(const Orbit& o, std::size_t n = kN, double noise_std = 0.0,
                      std::uint64_t seed = 1) {
  Trajectory t{std::vector<double>(n), std::vector<double>(n)};
  const double phi = o.phi_deg * kPi / 180.0;
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double theta = 2.0 * kPi * o.freq_hz * static_cast<double>(k) / kFs + o.phase_rad;
    const double u = o.semi_major * std::cos(theta);
    const double v = o.semi_minor * std::sin(theta);
    t.p1[k] = o.d1 + c * u - s * v;
    t.p2[k] = o.d2 + s * u + c * v;
    if (noise_std > 0.0) {
      t.p1[k] += noise_std * gauss(rng);
      t.p2[k] += noise_std * gauss(rng);
    }
  }
  return t;
}

// Difference of two axis orientations modulo 180°, in (−90, 90].
double angle_diff_deg(double a, double b) {
  double d = std::fmod(a - b, 180.0);
  if (d <= -90.0) d += 180.0;
  if (d > 90.0) d -= 180.0;
  return d;
}

// LS amplitude std of one cos/sin coefficient: √(2σ²/n) (DESIGN.md §5 CRLB for Â); at 3.6
// periods the regressors are slightly non-orthogonal (|sinc(2K)| ≈ 8 %), which inflates it by
// ≲ 2 %, covered by the 5 σ bounds below.
double coefficient_std(double sigma, std::size_t n) {
  return std::sqrt(2.0 * sigma * sigma / static_cast<double>(n));
}

// Orientation std from first-order SVD perturbation with iid coefficient noise σ_c:
// δθ = (A·u2ᵀΔM v1 + B·u1ᵀΔM v2) / (A² − B²) → std = σ_c √(A² + B²) / (A² − B²) rad.
double orientation_std_deg(double a, double b, double sigma_c) {
  return sigma_c * std::sqrt(a * a + b * b) / (a * a - b * b) * 180.0 / kPi;
}

const double kFrequencies[] = {15.37, 3.6};  // 15.37 and 3.6 periods in 2048 samples: non-integer
const double kOrientations[] = {-75.0, -30.0, 0.0, 30.0, 60.0, 90.0};
const double kPhases[] = {0.0, 0.3, 2.2};

struct Shape {
  const char* name;
  double a, b;
};
const Shape kShapes[] = {
    {"linear", 40.0, 0.1}, {"elliptical", 34.0, 21.5}, {"circular", 29.0, 27.4}};

// Noise-free the model is exact, so the LS solution is exact up to rounding: semi-axes to 1e-9
// relative (far inside the required 1 %), orientation to 1e-6°. An arc-length EFD or a plain
// DFT over 15.37 / 3.6 periods would be off by percent.
TEST(EfdEllipse, NoiseFreeExactAtNonIntegerPeriodCounts) {
  for (const Shape& sh : kShapes) {
    for (const double f : kFrequencies) {
      for (const double phi : kOrientations) {
        for (const double phase : kPhases) {
          const auto t = make_orbit({sh.a, sh.b, phi, phase, f});
          const Ellipse e = first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, kFs, f);
          ASSERT_TRUE(e.valid);
          EXPECT_NEAR(e.semi_major, sh.a, 1e-9 * sh.a) << sh.name << " f=" << f << " phi=" << phi;
          EXPECT_NEAR(e.semi_minor, sh.b, 1e-9 * sh.a) << sh.name << " f=" << f << " phi=" << phi;
          EXPECT_GE(e.semi_major, e.semi_minor);
          EXPECT_GT(e.orientation_deg, -90.0);
          EXPECT_LE(e.orientation_deg, 90.0);
          EXPECT_NEAR(angle_diff_deg(e.orientation_deg, phi), 0.0, 1e-6)
              << sh.name << " f=" << f << " phi=" << phi << " got " << e.orientation_deg;
        }
      }
    }
  }
}

// σ = 1 m/s² per component: semi-axes within 5 σ_c = 5 √(2σ²/n) = 0.156 m/s² (< 1 % of 21.5,
// 27.4, 29, 34, 40), the linear semi-minor as an absolute tolerance (its estimate of 0.1 is
// dominated by σ_c). Orientation within 5× its perturbation std.
TEST(EfdEllipse, NoisyOrbitsWithinLeastSquaresSpread) {
  const double sigma = 1.0;
  const double sc = coefficient_std(sigma, kN);
  std::uint64_t seed = 1000;
  for (const Shape& sh : kShapes) {
    for (const double f : kFrequencies) {
      for (const double phi : {-30.0, 45.0, 80.0}) {
        const auto t = make_orbit({sh.a, sh.b, phi, 0.7, f}, kN, sigma, ++seed);
        const Ellipse e = first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, kFs, f);
        ASSERT_TRUE(e.valid);
        EXPECT_NEAR(e.semi_major, sh.a, 5.0 * sc) << sh.name << " f=" << f << " phi=" << phi;
        EXPECT_NEAR(e.semi_minor, sh.b, 5.0 * sc) << sh.name << " f=" << f << " phi=" << phi;
        if (sh.b > 1.0) {
          EXPECT_LT(std::abs(e.semi_minor / sh.b - 1.0), 0.01) << sh.name;
        }
        EXPECT_LT(std::abs(e.semi_major / sh.a - 1.0), 0.01) << sh.name;
        EXPECT_NEAR(angle_diff_deg(e.orientation_deg, phi), 0.0,
                    5.0 * orientation_std_deg(sh.a, sh.b, sc))
            << sh.name << " f=" << f << " phi=" << phi;
      }
    }
  }
}

// The spread itself: over 300 noisy frames the semi-major std matches σ_c = √(2σ²/n) (first
// order: δσ1 = u1ᵀ ΔM v1). The sample std of 300 draws has relative std 1/√600 ≈ 4 %, so ±20 %
// is a 5 σ band; a fit that, e.g., ignored half the samples (√2 larger) fails.
TEST(EfdEllipse, SemiMajorSpreadMatchesLeastSquaresAmplitudeStd) {
  const double sigma = 1.0;
  const double sc = coefficient_std(sigma, kN);
  const int trials = 300;
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < trials; ++i) {
    const auto t = make_orbit({34.0, 21.5, 20.0, 0.4, 15.37}, kN, sigma, 5000 + i);
    const Ellipse e = first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, kFs, 15.37);
    sum += e.semi_major;
    sum2 += e.semi_major * e.semi_major;
  }
  const double mean = sum / trials;
  const double sd = std::sqrt((sum2 - trials * mean * mean) / (trials - 1));
  EXPECT_NEAR(sd / sc, 1.0, 0.2);
  EXPECT_NEAR(mean, 34.0, 5.0 * sc / std::sqrt(static_cast<double>(trials)) + 1e-3);
}

// Negating p1 (or p2) mirrors the orbit: orientation → −orientation (mod 180°). Negating both
// is a half-turn (a time shift of half a period): identical ellipse, bit for bit.
TEST(EfdEllipse, OrientationSignInvariance) {
  for (const Shape& sh : {kShapes[0], kShapes[1]}) {
    for (const double phi : {-60.0, -10.0, 25.0, 70.0}) {
      auto t = make_orbit({sh.a, sh.b, phi, 1.3, 15.37}, kN, 1.0, 77);
      const Ellipse e0 = first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, kFs, 15.37);
      auto neg = [](std::vector<double> v) {
        for (double& x : v) x = -x;
        return v;
      };
      const auto m1 = neg(t.p1);
      const auto m2 = neg(t.p2);
      const Ellipse e1 = first_harmonic_ellipse(m1.data(), t.p2.data(), kN, kFs, 15.37);
      const Ellipse e2 = first_harmonic_ellipse(t.p1.data(), m2.data(), kN, kFs, 15.37);
      const Ellipse e12 = first_harmonic_ellipse(m1.data(), m2.data(), kN, kFs, 15.37);
      EXPECT_NEAR(angle_diff_deg(e1.orientation_deg, -e0.orientation_deg), 0.0, 1e-9) << phi;
      EXPECT_NEAR(angle_diff_deg(e2.orientation_deg, -e0.orientation_deg), 0.0, 1e-9) << phi;
      EXPECT_EQ(e12.orientation_deg, e0.orientation_deg) << phi;
      EXPECT_EQ(e12.semi_major, e0.semi_major);
      EXPECT_EQ(e12.semi_minor, e0.semi_minor);
      EXPECT_NEAR(e1.semi_major, e0.semi_major, 1e-12 * sh.a);
      EXPECT_NEAR(e2.semi_minor, e0.semi_minor, 1e-12 * sh.a);
      // And all of them near the truth (σ = 1: see the noisy test for the bound).
      EXPECT_NEAR(angle_diff_deg(e0.orientation_deg, phi), 0.0,
                  5.0 * orientation_std_deg(sh.a, sh.b, coefficient_std(1.0, kN)));
    }
  }
}

TEST(EfdEllipse, InvalidInput) {
  const auto t = make_orbit({34.0, 21.5, 30.0, 0.0, 15.37});
  const auto expect_invalid = [](const Ellipse& e, const char* what) {
    EXPECT_FALSE(e.valid) << what;
    EXPECT_TRUE(std::isnan(e.semi_major)) << what;
    EXPECT_TRUE(std::isnan(e.semi_minor)) << what;
    EXPECT_TRUE(std::isnan(e.orientation_deg)) << what;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(first_harmonic_ellipse(t.p1.data(), t.p2.data(), 7, kFs, 15.37), "n < 8");
  expect_invalid(first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, kFs, 0.0), "f = 0");
  expect_invalid(first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, kFs, -3.0), "f < 0");
  expect_invalid(first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, kFs, nan), "f NaN");
  expect_invalid(first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, 0.0, 15.37), "fs = 0");
  expect_invalid(first_harmonic_ellipse(nullptr, t.p2.data(), kN, kFs, 15.37), "null");
  // At exactly Nyquist cos ωt vanishes at every (half-integer-centred) sample: singular Gram.
  expect_invalid(first_harmonic_ellipse(t.p1.data(), t.p2.data(), kN, kFs, kFs / 2.0), "Nyquist");
  auto bad = t;
  bad.p2[500] = nan;
  expect_invalid(first_harmonic_ellipse(bad.p1.data(), bad.p2.data(), kN, kFs, 15.37), "NaN");
  bad.p2[500] = std::numeric_limits<double>::infinity();
  expect_invalid(first_harmonic_ellipse(bad.p1.data(), bad.p2.data(), kN, kFs, 15.37), "inf");
  // The smallest accepted frame still fits exactly (8 samples, 15.37 Hz at 64 Hz).
  const auto s = make_orbit({34.0, 21.5, 30.0, 0.0, 15.37 * kFs / 64.0}, 8);
  const Ellipse e = first_harmonic_ellipse(s.p1.data(), s.p2.data(), 8, kFs, 15.37 * kFs / 64.0);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.semi_major, 34.0, 1e-9 * 34.0);
  EXPECT_NEAR(e.semi_minor, 21.5, 1e-9 * 34.0);
}

}  // namespace
}  // namespace orbitmon::core
