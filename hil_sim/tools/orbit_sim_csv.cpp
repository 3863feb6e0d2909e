// orbit-sim-csv: a simulated sieve recording as CSV (t,ax,ay,az in m/s², or raw int16 counts).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "orbitmon/hil_sim/orbit_signal.hpp"

int main(int argc, char** argv) {
  using orbitmon::hil_sim::OrbitTruth;
  CLI::App app{"Write a simulated orbital-screen recording as CSV for `orbitctl analyze`"};
  std::string orbit = "elliptical";
  double seconds = 3.0;
  double frequency_hz = 15.37;
  double noise = 1.0;
  double phi_g_deg = 30.0;
  double fs = 2048.0;
  std::uint64_t seed = 1;
  bool raw = false;
  const std::map<std::string, OrbitTruth> orbits{
      {"linear", orbitmon::hil_sim::linear_orbit()},
      {"elliptical", orbitmon::hil_sim::elliptical_orbit()},
      {"circular", orbitmon::hil_sim::circular_orbit()},
      {"dormant", orbitmon::hil_sim::dormant_machine()}};
  app.add_option("--orbit", orbit, "linear | elliptical | circular | dormant (paper Table 3)")
      ->check(CLI::IsMember({"linear", "elliptical", "circular", "dormant"}));
  app.add_option("--seconds", seconds, "length of the recording")->check(CLI::Range(0.01, 3600.0));
  app.add_option("--freq", frequency_hz, "orbit frequency in Hz")->check(CLI::Range(0.1, 1000.0));
  app.add_option("--noise", noise, "white noise σ per axis in m/s²")->check(CLI::Range(0.0, 100.0));
  app.add_option("--phi-g", phi_g_deg, "major axis from +x towards +y in degrees");
  app.add_option("--fs", fs, "sample rate in Hz")->check(CLI::Range(64.0, 100000.0));
  app.add_option("--seed", seed, "noise seed");
  app.add_flag("--raw", raw, "write int16 counts at ±16 g (2048 LSB/g) instead of m/s²");
  CLI11_PARSE(app, argc, argv);

  OrbitTruth truth = orbits.at(orbit);
  truth.frequency_hz = frequency_hz;
  truth.noise_std = Eigen::Vector3d::Constant(noise);
  truth.phi_g_deg = phi_g_deg;
  truth.sample_rate_hz = fs;
  truth.samples = static_cast<Eigen::Index>(std::llround(seconds * fs));
  const orbitmon::core::Frame frame = orbitmon::hil_sim::make_frame(truth, seed);

  constexpr double kLsbPerMs2 = 2048.0 / 9.80665;
  std::printf(raw ? "t,ax_raw,ay_raw,az_raw\n" : "t,ax,ay,az\n");
  for (Eigen::Index k = 0; k < frame.size(); ++k) {
    const double t = static_cast<double>(k) / fs;
    if (raw) {
      long c[3];
      for (int a = 0; a < 3; ++a) {
        c[a] = std::lround(std::clamp(frame.samples(a, k) * kLsbPerMs2, -32768.0, 32767.0));
      }
      std::printf("%.9f,%ld,%ld,%ld\n", t, c[0], c[1], c[2]);
    } else {
      std::printf("%.9f,%.6f,%.6f,%.6f\n", t, frame.samples(0, k), frame.samples(1, k),
                  frame.samples(2, k));
    }
  }
  return 0;
}
