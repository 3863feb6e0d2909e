#pragma once
// The `sim` sensor backend: hil_sim's simulated MPU-9250 driven by a scenario (physics and
// faults), read by the unmodified driver, on the monotonic clock or — with --virtual-time — on
// hil_sim's virtual clock, as fast as the processing keeps up. Only orbitmond's composition root
// includes hil_sim (DESIGN.md §2).

#include <memory>

#include "orbitmon/hil_sim/scenario.hpp"
#include "service/sensor_backend.hpp"

namespace orbitmon::orbitmond {

// `scenario` is already loaded (and so validated) by main.
[[nodiscard]] std::unique_ptr<firmware::SensorBackend> make_sim_backend(
    const firmware::ServiceConfig& config, hil_sim::Scenario scenario, bool virtual_time);

}  // namespace orbitmon::orbitmond
