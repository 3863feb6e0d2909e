#pragma once
// Synthetic frames with known truth for tests and benchmarks: the simulator's orbit signal under
// the names the tests use.

#include "orbitmon/hil_sim/orbit_signal.hpp"

namespace orbitmon::testing {

using hil_sim::circular_orbit;
using hil_sim::dormant_machine;
using hil_sim::elliptical_orbit;
using hil_sim::fill_frame;
using hil_sim::frequency_crlb_std_hz;
using hil_sim::linear_orbit;
using hil_sim::major_axis;
using hil_sim::make_frame;
using hil_sim::minor_axis;
using hil_sim::OrbitTruth;

}  // namespace orbitmon::testing
