#pragma once
// Principal component analysis of the mean-free orbit, eq. (25)-(26), the noise-corrected axis
// ratio and the orbit type.

#include <Eigen/Core>

#include "orbitmon/core/analysis_config.hpp"
#include "orbitmon/core/features.hpp"
#include "orbitmon/core/frame.hpp"

namespace orbitmon::core {

// PCA over the first n columns of `samples` about `mean`. Axes are the right singular vectors
// of eq. (25), sorted by descending singular value; each axis's sign is fixed so its largest
// component is positive (a convention only: nothing downstream depends on it).
[[nodiscard]] Pca compute_pca(const Samples& samples, Eigen::Index n, const Eigen::Vector3d& mean);

// b/a = sqrt((λ2-λ3)/(λ1-λ3)) from the eigenvalues λ1 ≥ λ2 ≥ λ3 of the covariance: the isotropic
// noise floor λ3 is removed from both in-plane variances.
[[nodiscard]] double noise_corrected_axis_ratio(const Eigen::Vector3d& eigenvalues_desc);

// Pure classification, no hysteresis (the service debounces).
[[nodiscard]] OrbitType classify_orbit(bool dormant, double axis_ratio, const AnalysisConfig& c);

// Principal components p_i = (m - mean)ᵀ v_i, eq. (26), for `count` samples into rows of `out`.
void project_components(const Samples& samples, Eigen::Index count, const Eigen::Vector3d& mean,
                        const Eigen::Matrix3d& axes, Samples& out);

}  // namespace orbitmon::core
