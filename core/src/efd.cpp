#include "orbitmon/core/efd.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace orbitmon::core {

namespace {
constexpr std::size_t kMinSamples = 8;
// Reciprocal condition bound for the 3 × 3 Gram matrix of [1, cos ωt, sin ωt]. It degenerates
// when ω → 0 (cos ≈ 1) or ω → π rad/sample (sin ≈ 0); then the coefficients are not determined.
constexpr double kMinPivotRatio = 1e-10;
}  // namespace

Ellipse first_harmonic_ellipse(const double* p1, const double* p2, std::size_t n,
                               double sample_rate_hz, double freq_hz) {
  Ellipse e;
  if (p1 == nullptr || p2 == nullptr || n < kMinSamples) return e;
  if (!std::isfinite(sample_rate_hz) || !(sample_rate_hz > 0.0)) return e;
  if (!std::isfinite(freq_hz) || !(freq_hz > 0.0)) return e;

  // Least squares p_j(t) ≈ d_j + a_j cos ωt + b_j sin ωt with the centred time
  // t_k = (k − (n−1)/2)/fs, which keeps the Gram matrix well conditioned. Both components
  // share the regressors, hence one Gram matrix G and two right-hand sides.
  const double omega = 2.0 * std::numbers::pi * freq_hz / sample_rate_hz;  // rad/sample
  const double centre = 0.5 * static_cast<double>(n - 1);
  Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> rhs = Eigen::Matrix<double, 3, 2>::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double y1 = p1[k];
    const double y2 = p2[k];
    if (!std::isfinite(y1) || !std::isfinite(y2)) return e;
    const double phase = omega * (static_cast<double>(k) - centre);
    const double c = std::cos(phase);
    const double s = std::sin(phase);
    gram(0, 1) += c;
    gram(0, 2) += s;
    gram(1, 1) += c * c;
    gram(1, 2) += c * s;
    gram(2, 2) += s * s;
    rhs(0, 0) += y1;
    rhs(1, 0) += c * y1;
    rhs(2, 0) += s * y1;
    rhs(0, 1) += y2;
    rhs(1, 1) += c * y2;
    rhs(2, 1) += s * y2;
  }
  gram(0, 0) = static_cast<double>(n);
  gram(1, 0) = gram(0, 1);
  gram(2, 0) = gram(0, 2);
  gram(2, 1) = gram(1, 2);

  const Eigen::LDLT<Eigen::Matrix3d> ldlt(gram);
  if (ldlt.info() != Eigen::Success) return e;
  const Eigen::Vector3d pivots = ldlt.vectorD();
  if (!(pivots.minCoeff() > kMinPivotRatio * pivots.maxCoeff())) return e;
  const Eigen::Matrix<double, 3, 2> coef = ldlt.solve(rhs);

  // Orbit (p1, p2)(t) − d = M [cos ωt, sin ωt]ᵀ, M = [[a1, b1], [a2, b2]]: an ellipse whose
  // semi-axes are the singular values of M and whose major axis is the left singular vector
  // of the largest one, i.e. the leading eigenvector of S = M Mᵀ (closed form for 2 × 2).
  const double a1 = coef(1, 0);
  const double b1 = coef(2, 0);
  const double a2 = coef(1, 1);
  const double b2 = coef(2, 1);
  const double s11 = a1 * a1 + b1 * b1;
  const double s22 = a2 * a2 + b2 * b2;
  const double s12 = a1 * a2 + b1 * b2;
  const double half_trace = 0.5 * (s11 + s22);
  const double radius = std::hypot(0.5 * (s11 - s22), s12);
  const double sigma1 = std::sqrt(half_trace + radius);
  // σ1·σ2 = |det M| avoids the cancellation in (tr − disc)/2 for a nearly linear orbit.
  const double det = std::abs(a1 * b2 - a2 * b1);
  const double sigma2 = sigma1 > 0.0 ? det / sigma1 : 0.0;
  if (!std::isfinite(sigma1) || !std::isfinite(sigma2)) return e;

  // Eigenvector angle of S: θ = ½ atan2(2 s12, s11 − s22) ∈ (−90°, 90°]. It depends on M only
  // through M Mᵀ, so it is invariant to the sign of the singular vectors, to the time origin,
  // and to negating both p1 and p2; negating one of them maps θ → −θ. For a circle (s12 = 0,
  // s11 = s22) the direction is undetermined and atan2(0, 0) = 0 is returned.
  double theta_deg = 0.5 * std::atan2(2.0 * s12, s11 - s22) * 180.0 / std::numbers::pi;
  if (theta_deg <= -90.0) theta_deg += 180.0;
  if (theta_deg > 90.0) theta_deg -= 180.0;

  e.valid = true;
  e.semi_major = sigma1;
  e.semi_minor = std::min(sigma2, sigma1);
  e.orientation_deg = theta_deg;
  return e;
}

}  // namespace orbitmon::core
