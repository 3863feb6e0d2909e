#pragma once
// Registration of coordinate frames against gravity, paper §6.3-6.4 (eq. 7, 8, 22-24):
// R_a (housing → machine) from a static capture at assembly, R_f (machine → gravity-aligned)
// in the field, static or running.
//
// One gravity vector fixes only two of the three rotation angles: rotation about gravity
// (yaw) is invisible to a static accelerometer. We return the minimal (shortest-arc) rotation
// that takes the measured gravity direction to +x and never pretend yaw is known.

#include <Eigen/Core>
#include <string>

#include "orbitmon/core/features.hpp"
#include "orbitmon/core/frame.hpp"

namespace orbitmon::core {

struct RegistrationConfig {
  double g_local_m_s2 = 9.81;              // local gravity g_L (9.80665 is standard gravity)
  double magnitude_tolerance_m_s2 = 0.15;  // | |m_DC| − g_L | above this: refused
  double static_max_std_m_s2 = 0.3;        // a static capture noisier than this was not still
  double min_samples = 256;                // effective samples averaged, at least
};

// The DC part of a capture: what a registration needs.
struct GravityCapture {
  Eigen::Vector3d mean = Eigen::Vector3d::Constant(kNaN);       // m/s²
  Eigen::Vector3d noise_std = Eigen::Vector3d::Constant(kNaN);  // per-sample σ about the DC part
  double samples = 0.0;                                         // averaged samples
  bool running = false;  // DC from whole periods of a running machine
};

// Static capture: mean and per-axis standard deviation of every sample.
[[nodiscard]] GravityCapture summarize_static(const Samples& samples);

// Running frame: the mean over whole periods (Features::gravity) with the sine fit's residual σ
// per axis as the noise (the oscillation itself averages out over whole periods).
[[nodiscard]] GravityCapture summarize_running(const Features& f);

// Pools captures (e.g. several frames): inverse-variance weighted mean per axis.
[[nodiscard]] GravityCapture combine(const GravityCapture& a, const GravityCapture& b);

enum class RegistrationError {
  none,
  too_few_samples,
  non_finite,
  not_still,           // static capture whose spread shows movement
  magnitude_mismatch,  // |DC| far from g_L: machine moving, or calibration wrong
};

struct RegistrationResult {
  RegistrationError error = RegistrationError::non_finite;
  std::string reason;  // one sentence for the technician when refused
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // maps the measured DC vector to +x
  double rotation_deg = kNaN;                              // how far the module was from level
  double angle_std_deg = kNaN;   // 1σ uncertainty of the gravity direction (both tilt axes)
  double noise_m_s2 = kNaN;      // RMS per-sample noise of the capture
  double magnitude_m_s2 = kNaN;  // |DC|
  [[nodiscard]] bool ok() const { return error == RegistrationError::none; }
};

[[nodiscard]] RegistrationResult register_to_gravity(const GravityCapture& capture,
                                                     const RegistrationConfig& config);

// The shortest-arc rotation R with R·d/|d| = +x (d ≠ 0). Antiparallel d gets a 180° turn about
// +z, a choice like any other (yaw is unobservable).
[[nodiscard]] Eigen::Matrix3d shortest_arc_to_up(const Eigen::Vector3d& direction);

// The paper's eq. (22): the leading right singular vector of the (uncentred) static data is the
// gravity direction up to sign. SVD signs are arbitrary, so orient it to agree with `reference`
// (the mean): the result cannot flip with the sign the solver happens to return.
[[nodiscard]] Eigen::Vector3d orient_like(const Eigen::Vector3d& singular_vector,
                                          const Eigen::Vector3d& reference);
[[nodiscard]] Eigen::Vector3d principal_gravity_direction(const Samples& samples);

}  // namespace orbitmon::core
