// The simulated sieve against the core's own calibration and registration: whatever the physics
// puts in, the core's maths with the true parameters must take out again.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "orbitmon/core/calibration_model.hpp"
#include "orbitmon/core/inclination.hpp"
#include "orbitmon/core/registration_apply.hpp"
#include "orbitmon/core/registration_fit.hpp"
#include "orbitmon/hil_sim/sieve_model.hpp"

namespace orbitmon::hil_sim {
namespace {

constexpr double kFs = 2048.0;
constexpr double kPi = std::numbers::pi;

// The paper's Table 2 chip: gains, offsets in mg, angles in degrees.
SensorParams paper_chip(double noise_sigma) {
  SensorParams p;
  p.calibration.gain = {0.9971, 0.9993, 0.9835};
  p.calibration.offset = Eigen::Vector3d(26.8196, 27.4924, 21.1213) * kMg_m_s2;
  p.calibration.angle_rad = Eigen::Vector3d(3.2975, -1.1998, 0.4977) * kPi / 180.0;
  p.noise_sigma_m_s2.setConstant(noise_sigma);
  return p;
}

SieveParams elliptical_sieve(double noise_sigma) {
  SieveParams p;
  p.orbit.frequency_hz = 16.0;  // 16 whole periods per 2048-sample second
  p.orbit.shape = {34.0, 21.5, 30.0};
  p.tilt = {0.3, -0.4};
  p.mounting = mounting_rotation({5.0, -3.0, 40.0});
  p.sensor = paper_chip(noise_sigma);
  p.initial_phase_rad = 0.7;
  return p;
}

core::Samples sample_chip(SieveModel& model, Eigen::Index n, double fs) {
  core::Samples raw(core::kAxes, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    raw.col(k) = model.acceleration_m_s2(static_cast<double>(k) / fs);
  }
  return raw;
}

// The core pipeline with the TRUE parameters: calibrate (1), then R_a (7), then R_f (8).
core::Samples calibrate_and_register(core::Samples s, const SieveModel& model, bool with_field) {
  core::apply_calibration(model.sensor().true_calibration(), s);
  core::rotate_samples(model.params().mounting, s);
  if (with_field) core::rotate_samples(field_rotation(model.params().tilt), s);
  return s;
}

TEST(SieveFrames, TiltConventionMatchesInclinationMonitor) {
  // about_z > 0 leans up towards +y; about_y > 0 towards −z (core/inclination.hpp).
  const Eigen::Vector3d up_z = up_in_machine({0.0, 0.5});
  EXPECT_GT(up_z.y(), 0.0);
  EXPECT_NEAR(std::atan2(up_z.y(), up_z.x()) * 180.0 / kPi, 0.5, 1e-12);
  const Eigen::Vector3d up_y = up_in_machine({0.5, 0.0});
  EXPECT_LT(up_y.z(), 0.0);
  EXPECT_NEAR(std::atan2(-up_y.z(), up_y.x()) * 180.0 / kPi, 0.5, 1e-12);
  // R_f takes the machine's up to +x, and it is the shortest arc (no yaw).
  const MachineTilt tilt{0.3, -0.4};
  EXPECT_TRUE(
      (field_rotation(tilt) * up_in_machine(tilt)).isApprox(Eigen::Vector3d::UnitX(), 1e-14));
  EXPECT_TRUE(field_rotation(tilt).isApprox(core::shortest_arc_to_up(up_in_machine(tilt)), 1e-12));
  EXPECT_NEAR(total_tilt_deg(tilt), 0.5, 1e-12);
}

TEST(SieveFrames, MountingRotationMapsHousingToMachine) {
  // A module turned 90° about z: its housing +x axis lies along machine +y.
  const Eigen::Matrix3d ra = mounting_rotation({0.0, 0.0, 90.0});
  EXPECT_TRUE((ra * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-14));
  // Same construction as the chip rotation R_m = Rz Ry Rx.
  const Eigen::Vector3d deg(5.0, -3.0, 40.0);
  EXPECT_TRUE(mounting_rotation(deg).isApprox(core::chip_rotation(deg * kPi / 180.0), 1e-14));
}

TEST(SievePhysics, CalibrationAndRegistrationRecoverMachineMotionExactly) {
  // Noise-free: every convention (inverse calibration, R_a and R_f directions) must be exact.
  SieveModel model(elliptical_sieve(0.0));
  const core::Samples raw = sample_chip(model, 2048, kFs);
  const core::Samples machine = calibrate_and_register(raw, model, false);
  const core::Samples field = calibrate_and_register(raw, model, true);
  const Eigen::Matrix3d rf = field_rotation(model.params().tilt);
  for (Eigen::Index k = 0; k < raw.cols(); ++k) {
    const SieveInstant s = model.instant(static_cast<double>(k) / kFs);
    const Eigen::Vector3d motion = orbit_acceleration(s.orbit, s.harmonics, s.theta_rad);
    const Eigen::Vector3d expect_machine = rf.transpose() * Eigen::Vector3d(9.81, 0, 0) + motion;
    ASSERT_LT((machine.col(k) - expect_machine).norm(), 1e-9) << "sample " << k;
    const Eigen::Vector3d expect_field = Eigen::Vector3d(9.81, 0, 0) + rf * motion;
    ASSERT_LT((field.col(k) - expect_field).norm(), 1e-9) << "sample " << k;
  }
  // Over whole periods the orbit averages out and the field frame reads gravity on +x.
  EXPECT_LT((field.rowwise().mean() - Eigen::Vector3d(9.81, 0, 0)).norm(), 1e-9);
}

TEST(SievePhysics, RecoveryResidualIsTheSensorNoise) {
  // With noise, the residual after the true calibration and registration is the chip noise
  // carried through A = R_a G R_m: zero mean (|mean| < 5σ/√N) and per-axis σ within 5 standard
  // errors of the sample σ (relative 1/√(2N)).
  const double sigma =
      noise_sigma_from_density(kMpu9250NoiseDensity_ug_rtHz, kMpu9250WideBandwidthHz);
  SieveModel model(elliptical_sieve(sigma));
  const Eigen::Index n = 8192;
  const core::Samples machine = calibrate_and_register(sample_chip(model, n, kFs), model, false);
  core::Samples residual(core::kAxes, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    residual.col(k) =
        machine.col(k) - machine_specific_force(model.instant(static_cast<double>(k) / kFs));
  }
  const Eigen::Matrix3d a = model.params().mounting * model.sensor().true_calibration().matrix;
  const double nd = static_cast<double>(n);
  for (int i = 0; i < 3; ++i) {
    const double expect_sigma = sigma * a.row(i).norm();
    const double mean = residual.row(i).mean();
    const double rms = std::sqrt((residual.row(i).array() - mean).square().sum() / (nd - 1.0));
    EXPECT_LT(std::abs(mean), 5.0 * expect_sigma / std::sqrt(nd)) << "axis " << i;
    EXPECT_NEAR(rms / expect_sigma, 1.0, 5.0 / std::sqrt(2.0 * nd)) << "axis " << i;
  }
}

TEST(SievePhysics, CoreRegistrationFindsTheTrueGravityDirections) {
  const double sigma = 0.095;
  // Assembly: a level machine at rest. The registration fixes the housing's up direction
  // (R_aᵀ x̂), not yaw, so compare directions.
  SieveParams p = elliptical_sieve(sigma);
  p.orbit.shape = {};
  p.tilt = {};
  SieveModel level(p);
  core::Samples s = sample_chip(level, 4096, kFs);
  core::apply_calibration(level.sensor().true_calibration(), s);
  const core::RegistrationConfig cfg;
  const core::RegistrationResult ra = core::register_to_gravity(core::summarize_static(s), cfg);
  ASSERT_TRUE(ra.ok()) << ra.reason;
  const Eigen::Vector3d true_up_housing = p.mounting.transpose() * Eigen::Vector3d::UnitX();
  const double ra_err_deg =
      std::acos(std::min(
          1.0, (ra.rotation.transpose() * Eigen::Vector3d::UnitX()).dot(true_up_housing))) *
      180.0 / kPi;
  EXPECT_LT(ra_err_deg, 5.0 * ra.angle_std_deg);

  // Field: the same machine tilted; on R_a-registered data the registration is R_f itself.
  p.tilt = {0.3, -0.4};
  SieveModel tilted(p);
  core::Samples f = sample_chip(tilted, 4096, kFs);
  core::apply_calibration(tilted.sensor().true_calibration(), f);
  core::rotate_samples(p.mounting, f);
  const core::GravityCapture capture = core::summarize_static(f);
  const core::RegistrationResult rf = core::register_to_gravity(capture, cfg);
  ASSERT_TRUE(rf.ok()) << rf.reason;
  const double rf_err_deg =
      Eigen::AngleAxisd(rf.rotation * field_rotation(p.tilt).transpose()).angle() * 180.0 / kPi;
  EXPECT_LT(rf_err_deg, 5.0 * rf.angle_std_deg);
  // The inclination monitor reads the tilt back in its own convention (reference = level).
  core::InclinationConfig icfg;
  const core::Tilt t = core::measure_tilt(
      capture.mean, capture.noise_std / std::sqrt(capture.samples), Eigen::Vector3d::UnitX(), icfg);
  EXPECT_NEAR(t.about_y_deg, 0.3, 5.0 * t.std_deg);
  EXPECT_NEAR(t.about_z_deg, -0.4, 5.0 * t.std_deg);
  EXPECT_NEAR(t.total_deg, 0.5, 5.0 * t.std_deg);
}

TEST(SievePhysics, PhaseIsTheIntegralOfTheDriftingFrequency) {
  SieveParams p = elliptical_sieve(0.0);
  p.orbit.frequency_hz = 15.0;
  p.orbit.frequency_drift_hz_per_s = 0.5;
  const SieveModel model(p);
  for (double t : {0.0, 0.37, 1.0, 9.99, 60.0}) {
    EXPECT_NEAR(model.frequency_hz(t), 15.0 + 0.5 * t, 1e-12);
    EXPECT_NEAR(model.phase_rad(t), 0.7 + 2.0 * kPi * (15.0 * t + 0.25 * t * t), 1e-9);
    const double h = 1e-5;
    const double rate = (model.phase_rad(t + h) - model.phase_rad(t - h)) / (2.0 * h);
    EXPECT_NEAR(rate / (2.0 * kPi), model.frequency_hz(t), 1e-6);
  }
}

TEST(SievePhysics, SamplesAtArbitraryTimesLieOnOneContinuousOrbit) {
  // Jittered sample times across 20 s of drift: consecutive samples δ apart may differ by at most
  // |a'|·δ ≤ A·2π f_max (1 + Σ k·r_k)·δ — no jumps from a phase restarted per call.
  SieveParams p = elliptical_sieve(0.0);
  p.orbit.frequency_hz = 12.0;
  p.orbit.frequency_drift_hz_per_s = 0.2;
  p.orbit.harmonics = {{2, 0.1, 0.3}};
  SieveModel model(p);
  const double f_max = 12.0 + 0.2 * 20.0;
  const double bound_per_s = 34.0 * 2.0 * kPi * f_max * (1.0 + 2.0 * 0.1);
  double t = 0.0;
  Eigen::Vector3d prev = model.acceleration_m_s2(t);
  for (int k = 0; k < 80000; ++k) {
    const double dt = 0.00025 * (1.0 + 0.01 * std::sin(0.37 * k));  // 4 kHz ± 1 %
    t += dt;
    const Eigen::Vector3d a = model.acceleration_m_s2(t);
    ASSERT_LE((a - prev).norm(), bound_per_s * dt * 1.0001) << "t = " << t;
    prev = a;
  }
}

TEST(SievePhysics, HarmonicsHaveTheirAmplitudeAndPhase) {
  SieveParams p = elliptical_sieve(0.0);
  p.tilt = {};
  p.orbit.shape = {30.0, 10.0, 20.0};
  p.orbit.harmonics = {{2, 0.1, 0.4}, {3, 0.05, -1.0}};
  p.initial_phase_rad = 0.0;
  const SieveModel model(p);
  const Eigen::Vector3d u = orbit_major_axis(20.0);
  const Eigen::Vector3d v = orbit_minor_axis(20.0);
  // One second = 16 whole periods: the DFT at k·f is exact (orthogonal), no leakage.
  const int n = 2048;
  for (const Harmonic& h : p.orbit.harmonics) {
    std::complex<double> major{0.0, 0.0};
    std::complex<double> minor{0.0, 0.0};
    for (int k = 0; k < n; ++k) {
      const SieveInstant s = model.instant(k / kFs);
      const Eigen::Vector3d a = orbit_acceleration(s.orbit, s.harmonics, s.theta_rad);
      const std::complex<double> e = std::polar(1.0, -h.order * 2.0 * kPi * 16.0 * k / kFs);
      major += u.dot(a) * e;
      minor += v.dot(a) * e;
    }
    major *= 2.0 / n;
    minor *= 2.0 / n;
    EXPECT_NEAR(std::abs(major), h.relative_amplitude * 30.0, 1e-9) << "order " << h.order;
    EXPECT_NEAR(std::abs(minor), h.relative_amplitude * 10.0, 1e-9) << "order " << h.order;
    EXPECT_NEAR(std::arg(major), h.phase_rad, 1e-9);              // cos(kθ + φ)
    EXPECT_NEAR(std::arg(minor), h.phase_rad - kPi / 2.0, 1e-9);  // sin(kθ + φ)
  }
}

TEST(SievePhysics, OffsetDriftsAtTheStatedMgPerDegree) {
  SieveParams p;
  p.orbit.shape = {};
  p.sensor = paper_chip(0.0);
  p.sensor.offset_drift_mg_per_c = {1.5, -1.5, 0.8};
  p.temperature = {{0.0, 25.0}, {100.0, 45.0}};
  SieveModel model(p);
  EXPECT_DOUBLE_EQ(model.temperature_c(50.0), 35.0);
  EXPECT_DOUBLE_EQ(model.temperature_c(500.0), 45.0);  // held after the last point
  const Eigen::Vector3d at25 = model.acceleration_m_s2(0.0);
  const Eigen::Vector3d at45 = model.acceleration_m_s2(100.0);
  const Eigen::Vector3d shift_mg = (at45 - at25) / kMg_m_s2;
  EXPECT_TRUE(shift_mg.isApprox(Eigen::Vector3d(30.0, -30.0, 16.0), 1e-9)) << shift_mg.transpose();
}

TEST(SievePhysics, NoiseSigmaIsTheDatasheetDensityOverTheBandwidth) {
  // 300 µg/√Hz over 1046 Hz: 9.70 mg = 0.0951 m/s² per sample.
  const double sigma = noise_sigma_from_density(300.0, 1046.0);
  EXPECT_NEAR(sigma, 300e-6 * 9.80665 * std::sqrt(1046.0), 1e-15);
  EXPECT_NEAR(sigma, 0.0951, 1e-4);

  SieveParams p;  // ideal chip, level, still; default noise is the MPU-9250 4 kHz mode
  p.orbit.shape = {};
  SieveModel model(p);
  const int n = 16000;  // 4 s at 4 kHz
  const core::Samples s = sample_chip(model, n, 4000.0);
  const double nd = n;
  Eigen::Matrix<double, 3, Eigen::Dynamic> centred = s.colwise() - s.rowwise().mean();
  for (int i = 0; i < 3; ++i) {
    const double std_i = std::sqrt(centred.row(i).squaredNorm() / (nd - 1.0));
    EXPECT_NEAR(std_i / sigma, 1.0, 5.0 / std::sqrt(2.0 * nd)) << "axis " << i;
    const Eigen::Vector3d expect_mean(9.81, 0.0, 0.0);
    EXPECT_NEAR(s.row(i).mean(), expect_mean[i], 5.0 * sigma / std::sqrt(nd));
    // White: lag-1 autocorrelation and cross-axis correlation within 5/√N of 0.
    const double lag1 =
        centred.row(i).head(n - 1).dot(centred.row(i).tail(n - 1)) / centred.row(i).squaredNorm();
    EXPECT_LT(std::abs(lag1), 5.0 / std::sqrt(nd)) << "axis " << i;
    const int j = (i + 1) % 3;
    const double cross =
        centred.row(i).dot(centred.row(j)) / (centred.row(i).norm() * centred.row(j).norm());
    EXPECT_LT(std::abs(cross), 5.0 / std::sqrt(nd)) << "axes " << i << "," << j;
  }
}

TEST(SievePhysics, MachineVibrationAddsInQuadrature) {
  SieveParams p;
  p.orbit.shape = {};
  p.sensor.noise_sigma_m_s2.setConstant(0.1);
  p.vibration_noise_m_s2 = 0.3;
  SieveModel model(p);
  const int n = 16000;
  const core::Samples s = sample_chip(model, n, 4000.0);
  const double expect = std::hypot(0.1, 0.3);
  for (int i = 0; i < 3; ++i) {
    const double mean = s.row(i).mean();
    const double std_i = std::sqrt((s.row(i).array() - mean).square().sum() / (n - 1.0));
    EXPECT_NEAR(std_i / expect, 1.0, 5.0 / std::sqrt(2.0 * n)) << "axis " << i;
  }
}

TEST(SievePhysics, IsAChipSignal) {
  SieveModel model(elliptical_sieve(0.1));
  ChipSignal& chip = model;
  EXPECT_EQ(chip.acceleration_m_s2(0.125), model.acceleration_m_s2(0.125));
  EXPECT_DOUBLE_EQ(chip.temperature_c(3.0), kReferenceTemperatureC);
}

TEST(SievePhysics, NoiseIsDeterministicPerSeedAndIndependentOfCallOrder) {
  SieveParams p = elliptical_sieve(0.1);
  SieveModel a(p);
  SieveModel b(p);
  p.seed = 2;
  SieveModel other(p);
  std::vector<Eigen::Vector3d> forward;
  for (int k = 0; k < 100; ++k) forward.push_back(a.acceleration_m_s2(k * 0.00025));
  for (int k = 99; k >= 0; --k) {
    EXPECT_EQ(b.acceleration_m_s2(k * 0.00025), forward[static_cast<std::size_t>(k)]);
  }
  EXPECT_NE(other.acceleration_m_s2(0.001), a.acceleration_m_s2(0.001));
}

}  // namespace
}  // namespace orbitmon::hil_sim
