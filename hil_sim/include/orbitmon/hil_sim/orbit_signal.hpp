#pragma once
// The sieve's orbit as a signal with known truth: gravity plus an elliptical orbit in the
// machine x-y plane plus white noise. The first piece of the simulator; the chip model, scenarios
// and faults build on it (issue 4). Tests and benchmarks use it through tests/support.

#include <cstdint>
#include <random>

#include "orbitmon/core/frame.hpp"

namespace orbitmon::hil_sim {

struct OrbitTruth {
  Eigen::Index samples = 2048;
  double sample_rate_hz = 2048.0;
  double frequency_hz = 15.37;
  double semi_major = 40.0;  // A1, m/s², along the major axis
  double semi_minor = 0.1;   // A2, m/s², along the minor axis (quarter period behind)
  double phi_g_deg = 30.0;   // major axis from +x towards +y
  double phase_rad = 0.3;    // of the major-axis motion at t = 0
  Eigen::Vector3d gravity{9.81, 0.0, 0.0};
  Eigen::Vector3d noise_std{1.0, 1.0, 1.0};  // white Gaussian, per axis
  // Time of sample k is k / fs (the frame's own start); the analysis centres it itself.
};

// The paper's Table 3 magnitudes.
OrbitTruth linear_orbit();      // 40 / 0.1 m/s²
OrbitTruth elliptical_orbit();  // 34 / 21.5 m/s²
OrbitTruth circular_orbit();    // 29 / 27.4 m/s²
OrbitTruth dormant_machine();   // noise only

// Deterministic for a given seed.
core::Frame make_frame(const OrbitTruth& truth, std::uint64_t seed);

// In place, reusing the frame's storage (for allocation tests and benchmarks).
void fill_frame(const OrbitTruth& truth, std::mt19937_64& rng, core::Frame& frame);

// Principal direction of the true orbit in machine coordinates.
Eigen::Vector3d major_axis(const OrbitTruth& truth);
Eigen::Vector3d minor_axis(const OrbitTruth& truth);

// CRLB standard deviation of the frequency (Hz) for the joint fit over all axes
// (DESIGN.md §5: var(ω) ≥ 24 / (N(N²-1) Σ A_i²/σ_i²) rad²/sample²).
double frequency_crlb_std_hz(const OrbitTruth& truth);

}  // namespace orbitmon::hil_sim
