#include "orbitmon/core/pca.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace orbitmon::core {

double noise_corrected_axis_ratio(const Eigen::Vector3d& l) {
  const double major = l[0] - l[2];
  const double minor = l[1] - l[2];
  if (!(major > 0.0)) return kNaN;
  return std::sqrt(std::max(minor, 0.0) / major);
}

Pca compute_pca(const Samples& samples, Eigen::Index n, const Eigen::Vector3d& mean) {
  Pca p;
  if (n < 3 || n > samples.cols()) return p;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d d = samples.col(k) - mean;
    cov.noalias() += d * d.transpose();
  }
  cov /= static_cast<double>(n);
  p.covariance = cov;

  // Fixed-size solver: no allocation. Eigen sorts ascending; we want descending.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return p;
  Eigen::Vector3d lambda;
  for (int i = 0; i < kAxes; ++i) {
    lambda[i] = std::max(eig.eigenvalues()[kAxes - 1 - i], 0.0);
    Eigen::Vector3d v = eig.eigenvectors().col(kAxes - 1 - i);
    Eigen::Index imax = 0;
    v.cwiseAbs().maxCoeff(&imax);
    if (v[imax] < 0.0) v = -v;
    p.axes.col(i) = v;
  }
  if (!(lambda[0] > 0.0)) return p;
  const Eigen::Vector3d s = (lambda * static_cast<double>(n)).cwiseSqrt();  // s_i = σ_i √n
  p.singular_values = s / s[0];
  p.component_std = lambda.cwiseSqrt();
  p.axis_ratio = noise_corrected_axis_ratio(lambda);
  p.valid = true;
  return p;
}

OrbitType classify_orbit(bool dormant, double axis_ratio, const AnalysisConfig& c) {
  if (dormant || !std::isfinite(axis_ratio)) return OrbitType::dormant;
  if (axis_ratio < c.linear_max_axis_ratio) return OrbitType::linear;
  if (axis_ratio >= c.circular_min_axis_ratio) return OrbitType::circular;
  return OrbitType::elliptical;
}

void project_components(const Samples& samples, Eigen::Index count, const Eigen::Vector3d& mean,
                        const Eigen::Matrix3d& axes, Samples& out) {
  // Explicit loop: a product of two expressions would make Eigen allocate a temporary.
  for (Eigen::Index k = 0; k < count; ++k) {
    const Eigen::Vector3d d = samples.col(k) - mean;
    out.col(k) = axes.transpose() * d;
  }
}

}  // namespace orbitmon::core
