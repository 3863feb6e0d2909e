#include "orbitmon/hil_sim/orbit_signal.hpp"

#include <cmath>
#include <numbers>

namespace orbitmon::hil_sim {

namespace {
OrbitTruth with_axes(double a1, double a2) {
  OrbitTruth t;
  t.semi_major = a1;
  t.semi_minor = a2;
  return t;
}
}  // namespace

OrbitTruth linear_orbit() {
  return with_axes(40.0, 0.1);
}
OrbitTruth elliptical_orbit() {
  return with_axes(34.0, 21.5);
}
OrbitTruth circular_orbit() {
  return with_axes(29.0, 27.4);
}
OrbitTruth dormant_machine() {
  return with_axes(0.0, 0.0);
}

Eigen::Vector3d major_axis(const OrbitTruth& truth) {
  const double phi = truth.phi_g_deg * std::numbers::pi / 180.0;
  return {std::cos(phi), std::sin(phi), 0.0};
}

Eigen::Vector3d minor_axis(const OrbitTruth& truth) {
  const double phi = truth.phi_g_deg * std::numbers::pi / 180.0;
  return {-std::sin(phi), std::cos(phi), 0.0};
}

void fill_frame(const OrbitTruth& truth, std::mt19937_64& rng, core::Frame& frame) {
  frame.samples.resize(core::kAxes, truth.samples);
  frame.sample_rate_hz = truth.sample_rate_hz;
  frame.start_time_ns = 0;
  frame.temperature_c = 25.0;
  const Eigen::Vector3d u = major_axis(truth);
  const Eigen::Vector3d v = minor_axis(truth);
  const double omega = 2.0 * std::numbers::pi * truth.frequency_hz / truth.sample_rate_hz;
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (Eigen::Index k = 0; k < truth.samples; ++k) {
    const double theta = omega * static_cast<double>(k) + truth.phase_rad;
    const Eigen::Vector3d motion =
        truth.semi_major * std::cos(theta) * u + truth.semi_minor * std::sin(theta) * v;
    for (int a = 0; a < core::kAxes; ++a) {
      frame.samples(a, k) = truth.gravity[a] + motion[a] + truth.noise_std[a] * gauss(rng);
    }
  }
}

core::Frame make_frame(const OrbitTruth& truth, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  core::Frame frame;
  fill_frame(truth, rng, frame);
  return frame;
}

double frequency_crlb_std_hz(const OrbitTruth& truth) {
  const Eigen::Vector3d u = major_axis(truth);
  const Eigen::Vector3d v = minor_axis(truth);
  double snr_sum = 0.0;  // Σ A_i² / σ_i² over machine axes
  for (int a = 0; a < core::kAxes; ++a) {
    const double amp2 = std::pow(truth.semi_major * u[a], 2) + std::pow(truth.semi_minor * v[a], 2);
    snr_sum += amp2 / (truth.noise_std[a] * truth.noise_std[a]);
  }
  const double n = static_cast<double>(truth.samples);
  const double var_omega = 24.0 / (n * (n * n - 1.0) * snr_sum);  // rad²/sample²
  return std::sqrt(var_omega) * truth.sample_rate_hz / (2.0 * std::numbers::pi);
}

}  // namespace orbitmon::hil_sim
