#include "orbitmon/core/registration_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace orbitmon::core {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;

std::string format(const char* fmt, double a, double b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}
}  // namespace

GravityCapture summarize_static(const Samples& samples) {
  GravityCapture c;
  const Eigen::Index n = samples.cols();
  if (n < 2) return c;
  c.mean = samples.rowwise().mean();
  for (int a = 0; a < kAxes; ++a) {
    c.noise_std[a] =
        std::sqrt((samples.row(a).array() - c.mean[a]).square().sum() / static_cast<double>(n - 1));
  }
  c.samples = static_cast<double>(n);
  return c;
}

GravityCapture summarize_running(const Features& f) {
  GravityCapture c;
  if (f.dormant || !f.sine.valid) return c;
  c.mean = f.gravity;
  for (int a = 0; a < kAxes; ++a) c.noise_std[a] = f.sine.axis[a].residual_std;
  c.samples = static_cast<double>(f.trimmed_samples);
  c.running = true;
  return c;
}

GravityCapture combine(const GravityCapture& a, const GravityCapture& b) {
  if (!(a.samples > 0.0)) return b;
  if (!(b.samples > 0.0)) return a;
  GravityCapture c;
  c.samples = a.samples + b.samples;
  c.running = a.running || b.running;
  for (int i = 0; i < kAxes; ++i) {
    // Weights n/σ²: the inverse variance of each capture's mean.
    const double wa = a.samples / std::max(a.noise_std[i] * a.noise_std[i], 1e-300);
    const double wb = b.samples / std::max(b.noise_std[i] * b.noise_std[i], 1e-300);
    c.mean[i] = (wa * a.mean[i] + wb * b.mean[i]) / (wa + wb);
    // Per-sample σ consistent with the pooled mean's variance 1/(wa + wb) over c.samples.
    c.noise_std[i] = std::sqrt(c.samples / (wa + wb));
  }
  return c;
}

Eigen::Matrix3d shortest_arc_to_up(const Eigen::Vector3d& direction) {
  const Eigen::Vector3d d = direction.normalized();
  if (d.dot(Eigen::Vector3d::UnitX()) < -1.0 + 1e-12) {
    return Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  return Eigen::Quaterniond::FromTwoVectors(d, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

Eigen::Vector3d orient_like(const Eigen::Vector3d& singular_vector,
                            const Eigen::Vector3d& reference) {
  return singular_vector.dot(reference) < 0.0 ? Eigen::Vector3d(-singular_vector) : singular_vector;
}

Eigen::Vector3d principal_gravity_direction(const Samples& samples) {
  // MᵀM/n: its leading eigenvector is the leading right singular vector of M (eq. 22).
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  for (Eigen::Index k = 0; k < samples.cols(); ++k) {
    const Eigen::Vector3d v = samples.col(k);
    second_moment.noalias() += v * v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(second_moment);
  const Eigen::Vector3d mean = samples.rowwise().mean();
  return orient_like(eig.eigenvectors().col(2), mean);
}

RegistrationResult register_to_gravity(const GravityCapture& capture,
                                       const RegistrationConfig& config) {
  RegistrationResult r;
  if (!capture.mean.allFinite() || !capture.noise_std.allFinite()) {
    r.error = RegistrationError::non_finite;
    r.reason = "the capture has no usable DC vector (no samples, NaN or a dormant/invalid frame)";
    return r;
  }
  if (capture.samples < config.min_samples) {
    r.error = RegistrationError::too_few_samples;
    r.reason = format("only %.0f samples were averaged; at least %.0f are needed", capture.samples,
                      config.min_samples);
    return r;
  }
  r.magnitude_m_s2 = capture.mean.norm();
  r.noise_m_s2 = std::sqrt(capture.noise_std.squaredNorm() / kAxes);
  const double worst = capture.noise_std.maxCoeff();
  if (!capture.running && worst > config.static_max_std_m_s2) {
    r.error = RegistrationError::not_still;
    r.reason = format("the module was not still: an axis spread of %.3f m/s² exceeds %.3f m/s²",
                      worst, config.static_max_std_m_s2);
    return r;
  }
  if (std::abs(r.magnitude_m_s2 - config.g_local_m_s2) > config.magnitude_tolerance_m_s2) {
    r.error = RegistrationError::magnitude_mismatch;
    r.reason = format(
        "the DC vector is %.3f m/s², more than the tolerance from g_L = %.3f m/s² (machine moving "
        "or calibration wrong)",
        r.magnitude_m_s2, config.g_local_m_s2);
    return r;
  }
  r.rotation = shortest_arc_to_up(capture.mean);
  r.rotation_deg = std::acos(std::clamp(capture.mean.x() / r.magnitude_m_s2, -1.0, 1.0)) * kDeg;
  // Direction uncertainty: the covariance of the mean projected perpendicular to gravity.
  const Eigen::Vector3d u = capture.mean / r.magnitude_m_s2;
  const Eigen::Matrix3d perp = Eigen::Matrix3d::Identity() - u * u.transpose();
  const Eigen::Matrix3d cov_mean =
      capture.noise_std.array().square().matrix().asDiagonal() * (1.0 / capture.samples);
  r.angle_std_deg = std::sqrt((perp * cov_mean * perp).trace()) / r.magnitude_m_s2 * kDeg;
  r.error = RegistrationError::none;
  return r;
}

}  // namespace orbitmon::core
