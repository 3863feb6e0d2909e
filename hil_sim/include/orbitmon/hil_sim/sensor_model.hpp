#pragma once
// The accelerometer between the housing frame and the chip's output: the paper's calibration
// model (eq. 1) run backwards, a temperature-dependent zero-g level and white noise. The chip
// model downstream converts to counts (2048 LSB/g), saturates at ±16 g and quantises.

#include <Eigen/Core>

#include "orbitmon/core/calibration_model.hpp"
#include "orbitmon/hil_sim/chip_signal.hpp"  // kStandardGravity_m_s2

namespace orbitmon::hil_sim {

// mg and g are defined with standard gravity (docs/algorithms.md), not with g_L.
inline constexpr double kMg_m_s2 = kStandardGravity_m_s2 * 1e-3;
inline constexpr double kReferenceTemperatureC = 25.0;  // offsets hold at this temperature

// MPU-9250 datasheet: noise power spectral density 300 µg/√Hz; with ACCEL_FCHOICE_B = 1 the
// accelerometer runs at 4 kHz with ≈1.046 kHz bandwidth (DESIGN.md §4).
inline constexpr double kMpu9250NoiseDensity_ug_rtHz = 300.0;
inline constexpr double kMpu9250WideBandwidthHz = 1046.0;

// Per-sample σ (m/s²) of white noise of the given density over the given bandwidth:
// σ = density·√B. For the 4 kHz mode: 300 µg/√Hz · √1046 Hz ≈ 9.7 mg ≈ 0.095 m/s²; at 1 kHz ODR
// with the 184 Hz DLPF ≈ 4.1 mg ≈ 0.040 m/s². (B is the 3 dB bandwidth, a close stand-in for the
// equivalent noise bandwidth; the filter's sample-to-sample correlation is not modelled.)
[[nodiscard]] double noise_sigma_from_density(double density_ug_rtHz, double bandwidth_hz);

struct SensorParams {
  // The chip's TRUE misalignment R_m, gains G and offsets c in the sense of eq. (1): a perfect
  // calibration m_c = G R_m m + c recovers the housing-frame specific force.
  core::CalibrationParams calibration{};
  // Zero-g level change in the chip's own axes, mg per °C about kReferenceTemperatureC
  // (MPU-9250 class: up to ±1.5 mg/°C).
  Eigen::Vector3d offset_drift_mg_per_c = Eigen::Vector3d::Zero();
  // White noise per sample in chip axes, m/s² (default: the MPU-9250 4 kHz mode).
  Eigen::Vector3d noise_sigma_m_s2 = Eigen::Vector3d::Constant(
      noise_sigma_from_density(kMpu9250NoiseDensity_ug_rtHz, kMpu9250WideBandwidthHz));
};

class SensorModel {
 public:
  explicit SensorModel(const SensorParams& params);

  // Noise-free chip reading in m/s² (chip axes, uncalibrated) for the true housing-frame
  // specific force m_c: m = (G R_m)⁻¹ (m_c − c) + drift·(T − 25 °C).
  [[nodiscard]] Eigen::Vector3d chip_reading(const Eigen::Vector3d& housing_m_s2,
                                             double temperature_c) const noexcept;

  // The chip's zero-g level shift at a temperature, chip axes, m/s².
  [[nodiscard]] Eigen::Vector3d offset_shift_m_s2(double temperature_c) const noexcept;

  [[nodiscard]] const SensorParams& params() const noexcept { return params_; }
  // The true calibration as an affine map (what a perfect calibration fit returns).
  [[nodiscard]] const core::AffineMap& true_calibration() const noexcept { return affine_; }

 private:
  SensorParams params_;
  core::AffineMap affine_;
  Eigen::Matrix3d inverse_;  // (G R_m)⁻¹, precomputed: the sampler calls this at 4 kHz
};

}  // namespace orbitmon::hil_sim
