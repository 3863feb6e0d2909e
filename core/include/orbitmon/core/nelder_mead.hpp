#pragma once
// Fixed-dimension Nelder-Mead simplex minimiser, header-only and allocation-free: the simplex
// lives in std::array storage and the objective is any callable taking
// `const std::array<double, N>&`, invoked directly (no std::function).
//
// Why not NLopt: its LN_NELDERMEAD mallocs six blocks per optimize() call, and the per-frame
// analysis must not allocate. NLopt stays the reference implementation in the tests
// (tests/core/nelder_mead_test.cpp reaches the same minima with both).
//
// Algorithm: the standard one as stated by Lagarias, Reeds, Wright & Wright (SIAM J. Optim. 9,
// 1998), coefficients reflection 1, expansion 2, contraction 0.5, shrink 0.5, with
// outside/inside contraction. Non-finite objective values are treated as +∞, so the simplex
// moves away from them.
//
// Termination (checked before every iteration): converged when BOTH the simplex is small,
// max over vertices and coordinates of |x_i[j] - x_best[j]| / x_tolerance[j] ≤ 1, AND the
// function values agree, f_worst - f_best ≤ f_tolerance; otherwise stop unconverged when the
// evaluation budget is spent.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace orbitmon::core {

template <std::size_t N>
struct NelderMeadOptions {
  std::size_t max_evaluations = 1000;
  std::array<double, N> x_tolerance{};  // absolute, per coordinate (0 = must collapse exactly)
  double f_tolerance = 0.0;             // absolute spread of f over the simplex
};

template <std::size_t N>
struct NelderMeadResult {
  std::array<double, N> x{};
  double f = std::numeric_limits<double>::quiet_NaN();
  std::size_t evaluations = 0;
  bool converged = false;
};

// Minimises f from x0. The initial simplex is x0 and x0 + step[j] e_j (j = 0..N-1), so `step`
// sets the initial search scale per coordinate (a zero step is replaced by 1e-3·max(|x0_j|, 1)).
template <std::size_t N, class F>
[[nodiscard]] NelderMeadResult<N> nelder_mead(F&& f, const std::array<double, N>& x0,
                                              const std::array<double, N>& step,
                                              const NelderMeadOptions<N>& options) {
  static_assert(N >= 1, "dimension must be positive");
  using Point = std::array<double, N>;
  constexpr double kReflect = 1.0;
  constexpr double kExpand = 2.0;
  constexpr double kContract = 0.5;
  constexpr double kShrink = 0.5;
  constexpr double kInf = std::numeric_limits<double>::infinity();

  NelderMeadResult<N> result;
  std::size_t evaluations = 0;
  auto eval = [&](const Point& p) {
    ++evaluations;
    const double v = f(p);
    return std::isfinite(v) ? v : kInf;
  };

  std::array<Point, N + 1> x{};
  std::array<double, N + 1> fx{};
  x[0] = x0;
  fx[0] = eval(x0);
  for (std::size_t j = 0; j < N; ++j) {
    x[j + 1] = x0;
    const double s = step[j] != 0.0 ? step[j] : 1e-3 * std::max(std::abs(x0[j]), 1.0);
    x[j + 1][j] += s;
    fx[j + 1] = eval(x[j + 1]);
  }

  // order[0] is the best vertex, order[N] the worst; sorting indices keeps the points in place.
  std::array<std::size_t, N + 1> order{};
  for (std::size_t i = 0; i <= N; ++i) order[i] = i;
  auto sort_vertices = [&] {
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return fx[a] < fx[b]; });
  };
  auto converged = [&] {
    const std::size_t best = order[0];
    if (!(fx[order[N]] - fx[best] <= options.f_tolerance)) return false;
    for (std::size_t i = 1; i <= N; ++i) {
      for (std::size_t j = 0; j < N; ++j) {
        if (!(std::abs(x[order[i]][j] - x[best][j]) <= options.x_tolerance[j])) return false;
      }
    }
    return true;
  };
  // c + t (p - c)
  auto along = [](const Point& c, const Point& p, double t) {
    Point out;
    for (std::size_t j = 0; j < N; ++j) out[j] = c[j] + t * (p[j] - c[j]);
    return out;
  };

  sort_vertices();
  bool done = converged();
  while (!done && evaluations < options.max_evaluations) {
    const std::size_t worst = order[N];
    const std::size_t second_worst = order[N - 1];
    const std::size_t best = order[0];

    Point centroid{};
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j < N; ++j) centroid[j] += x[order[i]][j];
    }
    for (std::size_t j = 0; j < N; ++j) centroid[j] /= static_cast<double>(N);

    const Point xr = along(centroid, x[worst], -kReflect);
    const double fr = eval(xr);
    if (fr < fx[best]) {
      const Point xe = along(centroid, x[worst], -kReflect * kExpand);
      const double fe = eval(xe);
      if (fe < fr) {
        x[worst] = xe;
        fx[worst] = fe;
      } else {
        x[worst] = xr;
        fx[worst] = fr;
      }
    } else if (fr < fx[second_worst]) {
      x[worst] = xr;
      fx[worst] = fr;
    } else {
      bool accepted = false;
      if (fr < fx[worst]) {  // outside contraction, towards the reflected point
        const Point xc = along(centroid, x[worst], -kReflect * kContract);
        const double fc = eval(xc);
        if (fc <= fr) {
          x[worst] = xc;
          fx[worst] = fc;
          accepted = true;
        }
      } else {  // inside contraction, towards the worst point
        const Point xc = along(centroid, x[worst], kContract);
        const double fc = eval(xc);
        if (fc < fx[worst]) {
          x[worst] = xc;
          fx[worst] = fc;
          accepted = true;
        }
      }
      if (!accepted) {  // shrink every vertex towards the best
        for (std::size_t i = 1; i <= N; ++i) {
          const std::size_t k = order[i];
          x[k] = along(x[best], x[k], kShrink);
          fx[k] = eval(x[k]);
        }
      }
    }
    sort_vertices();
    done = converged();
  }

  result.x = x[order[0]];
  result.f = fx[order[0]];
  result.evaluations = evaluations;
  result.converged = done;
  return result;
}

}  // namespace orbitmon::core
