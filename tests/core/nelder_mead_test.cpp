// The allocation-free Nelder-Mead against NLopt's LN_NELDERMEAD (the reference) on the same
// objectives from the same start and initial simplex scale.
#include "orbitmon/core/nelder_mead.hpp"

#include <gtest/gtest.h>

#include <nlopt.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <type_traits>
#include <vector>

#include "orbitmon/core/pdf_fit.hpp"

namespace orbitmon::core {
namespace {

// Plain data only: nothing in the minimiser's state can own heap memory.
static_assert(std::is_trivially_copyable_v<NelderMeadResult<3>>);
static_assert(std::is_trivially_copyable_v<NelderMeadOptions<3>>);

using P3 = std::array<double, 3>;

double rosenbrock3(const P3& x) {
  double f = 0.0;
  for (std::size_t i = 0; i + 1 < 3; ++i) {
    f += 100.0 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1.0 - x[i]) * (1.0 - x[i]);
  }
  return f;
}

// NLopt's NM with the same start, initial steps and stopping rules (it checks them per step
// rather than on the whole simplex, which is why the comparison needs a tolerance).
template <class F>
std::pair<P3, double> nlopt_minimise(F& f, const P3& x0, const P3& step, double xtol, double ftol,
                                     int max_evaluations) {
  nlopt::opt opt(nlopt::LN_NELDERMEAD, 3);
  auto trampoline = [](const std::vector<double>& x, std::vector<double>& /*grad*/,
                       void* data) -> double {
    return (*static_cast<F*>(data))(P3{x[0], x[1], x[2]});
  };
  opt.set_min_objective(trampoline, &f);
  opt.set_initial_step(std::vector<double>(step.begin(), step.end()));
  opt.set_xtol_abs(xtol);
  opt.set_ftol_abs(ftol);
  opt.set_maxeval(max_evaluations);
  std::vector<double> x(x0.begin(), x0.end());
  double minf = 0.0;
  try {
    opt.optimize(x, minf);
  } catch (const nlopt::roundoff_limited&) {
    // The best point so far is in x; good enough for a comparison.
  }
  return {P3{x[0], x[1], x[2]}, minf};
}

// Rosenbrock in 3-D has its only minimum at (1, 1, 1), in a curved valley. Both minimisers
// stop with the simplex ~1e-10 wide; 1e-6 on the point is far above that and far below any
// other candidate point.
TEST(NelderMead, MatchesNloptOnRosenbrock) {
  const P3 x0{-1.2, 1.0, 0.8};
  const P3 step{0.5, 0.5, 0.5};
  NelderMeadOptions<3> options;
  options.max_evaluations = 20000;
  options.x_tolerance = {1e-10, 1e-10, 1e-10};
  options.f_tolerance = 1e-20;
  const NelderMeadResult<3> ours = nelder_mead(rosenbrock3, x0, step, options);
  auto f = [](const P3& x) { return rosenbrock3(x); };
  const auto [theirs, their_f] = nlopt_minimise(f, x0, step, 1e-10, 1e-20, 20000);

  EXPECT_TRUE(ours.converged);
  EXPECT_LT(ours.f, 1e-12);
  EXPECT_LT(their_f, 1e-12);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(ours.x[j], 1.0, 1e-6);
    EXPECT_NEAR(theirs[j], 1.0, 1e-6);
    EXPECT_NEAR(ours.x[j], theirs[j], 1e-6);
  }
  EXPECT_LE(ours.evaluations, options.max_evaluations);
}

// The PDF L1 objective (36) of a real histogram (sine + noise, the paper's Table 3 sizes),
// from a start ~10 % off. The objective is piecewise smooth (kinks where a model bin crosses
// its histogram bin), so two different simplex paths stop at slightly different points of the
// same bottom (observed: ΔL1 ≤ 7e-6, ΔR ≤ 4e-6 R, Δσ, Δμ ≤ 2.2e-4 σ). Tolerances: L1 within
// 5e-5, a third of the resolution the fitter itself works to (0.3/n; one sample changing bin
// moves the L1 by 2/n); R within 2e-4 R, σ and μ within 2e-3 σ, all ≥ 10x below the
// statistical spread of the estimates (R: ≥ 0.25 % of R, σ: ≥ 7 %).
TEST(NelderMead, MatchesNloptOnThePdfObjective) {
  struct Case {
    double R;
    double sigma;
    std::uint64_t seed;
  };
  for (const Case c : {Case{40.0, 3.0, 1}, Case{21.5, 2.0, 2}, Case{29.0, 1.6, 3},
                       Case{40.0, 1.25, 4}, Case{10.0, 6.0, 5}}) {
    const std::size_t n = 2048;
    std::mt19937_64 rng(c.seed);
    std::normal_distribution<double> noise(0.0, c.sigma);
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k) {
      x[k] =
          c.R * std::cos(2.0 * std::numbers::pi * 15.37 * static_cast<double>(k) / 2048.0 + 0.4) +
          noise(rng);
    }
    PdfFitter fitter(AnalysisConfig{});
    ASSERT_TRUE(fitter.fit(x.data(), n).valid);  // builds the histogram

    auto objective = [&fitter](const P3& p) { return fitter.residual(p[0], p[1], p[2]); };
    const P3 x0{0.9 * c.R, 1.5 * c.sigma, 0.1 * c.sigma};
    const P3 step{0.05 * c.R, 0.5 * c.sigma, 0.2 * c.sigma};
    const double xtol = 1e-6 * c.R;
    const double ftol = 1e-9;
    NelderMeadOptions<3> options;
    options.max_evaluations = 3000;
    options.x_tolerance = {xtol, xtol, xtol};
    options.f_tolerance = ftol;
    const NelderMeadResult<3> ours = nelder_mead(objective, x0, step, options);
    const auto [theirs, their_f] = nlopt_minimise(objective, x0, step, xtol, ftol, 3000);

    EXPECT_NEAR(ours.f, their_f, 5e-5) << "R=" << c.R;
    EXPECT_NEAR(std::abs(ours.x[0]), std::abs(theirs[0]), 2e-4 * c.R) << "R=" << c.R;
    EXPECT_NEAR(std::abs(ours.x[1]), std::abs(theirs[1]), 2e-3 * c.sigma) << "R=" << c.R;
    EXPECT_NEAR(ours.x[2], theirs[2], 2e-3 * c.sigma) << "R=" << c.R;
    const double f_resolution = 0.3 / static_cast<double>(n);
    // And both found a point at least as good as the truth (μ = 0) to that resolution.
    EXPECT_LE(ours.f, fitter.residual(c.R, c.sigma, 0.0) + f_resolution);
    EXPECT_LE(their_f, fitter.residual(c.R, c.sigma, 0.0) + f_resolution);
  }
}

TEST(NelderMead, FindsAQuadraticMinimumExactly) {
  auto f = [](const P3& x) {
    return 3.0 * (x[0] - 1.0) * (x[0] - 1.0) + 0.5 * (x[1] + 2.0) * (x[1] + 2.0) +
           (x[2] - 0.25) * (x[2] - 0.25) + 0.5 * (x[0] - 1.0) * (x[2] - 0.25) + 7.0;
  };
  NelderMeadOptions<3> options;
  options.x_tolerance = {1e-9, 1e-9, 1e-9};
  options.f_tolerance = 1e-15;
  const NelderMeadResult<3> r = nelder_mead(f, P3{0.0, 0.0, 0.0}, P3{1.0, 1.0, 1.0}, options);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 1.0, 1e-7);
  EXPECT_NEAR(r.x[1], -2.0, 1e-7);
  EXPECT_NEAR(r.x[2], 0.25, 1e-7);
  EXPECT_NEAR(r.f, 7.0, 1e-13);
}

// The budget: stops at the first iteration boundary at or after max_evaluations, i.e. it can
// exceed it by at most one iteration minus one evaluation (N + 1: reflection, contraction
// and N shrink evaluations).
TEST(NelderMead, RespectsTheEvaluationBudget) {
  NelderMeadOptions<3> options;
  options.max_evaluations = 40;
  options.x_tolerance = {1e-14, 1e-14, 1e-14};
  const NelderMeadResult<3> r =
      nelder_mead(rosenbrock3, P3{-1.2, 1.0, 0.8}, P3{0.5, 0.5, 0.5}, options);
  EXPECT_FALSE(r.converged);
  EXPECT_GE(r.evaluations, 40u);
  EXPECT_LE(r.evaluations, 40u + 3u + 1u);
  EXPECT_TRUE(std::isfinite(r.f));
}

// Non-finite values are +∞ to the simplex: it stays in the finite region.
TEST(NelderMead, AvoidsNonFiniteRegions) {
  auto f = [](const std::array<double, 2>& x) {
    if (x[0] < 0.5) return std::numeric_limits<double>::quiet_NaN();
    return (x[0] - 2.0) * (x[0] - 2.0) + (x[1] - 1.0) * (x[1] - 1.0);
  };
  NelderMeadOptions<2> options;
  options.x_tolerance = {1e-8, 1e-8};
  options.f_tolerance = 1e-14;
  const NelderMeadResult<2> r =
      nelder_mead(f, std::array<double, 2>{3.0, 3.0}, std::array<double, 2>{-2.0, -2.0}, options);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 2.0, 1e-6);
  EXPECT_NEAR(r.x[1], 1.0, 1e-6);
}

TEST(NelderMead, OneDimension) {
  auto f = [](const std::array<double, 1>& x) { return std::cosh(x[0] - 0.7); };
  NelderMeadOptions<1> options;
  options.x_tolerance = {1e-10};
  options.f_tolerance = 1e-16;
  const NelderMeadResult<1> r =
      nelder_mead(f, std::array<double, 1>{5.0}, std::array<double, 1>{0.0}, options);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 0.7, 1e-7);
}

}  // namespace
}  // namespace orbitmon::core
