#pragma once
// Applies a scenario's chip and bus faults (unplug, stuck data, transfer errors, FIFO overflow)
// to the simulated MPU-9250 at their scenario times. It sits between the driver and the chip as a
// RegisterBus, so each fault is injected on the thread driving the bus, between two transfers, as
// SimMpu9250 requires. Saturation shocks are not here: ScenarioPlayer adds them to the signal.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "orbitmon/firmware/clock.hpp"
#include "orbitmon/firmware/register_bus.hpp"
#include "orbitmon/hil_sim/scenario.hpp"
#include "orbitmon/hil_sim/sim_mpu9250.hpp"

namespace orbitmon::orbitmond {

class ScenarioFaultBus final : public firmware::RegisterBus {
 public:
  // `origin_ns`: the Clock time of scenario time zero.
  ScenarioFaultBus(hil_sim::SimMpu9250& chip, const firmware::Clock& clock, std::int64_t origin_ns,
                   const std::vector<hil_sim::FaultEvent>& faults);

  firmware::BusError read(std::uint8_t reg, std::uint8_t* data, std::size_t n) noexcept override;
  firmware::BusError write(std::uint8_t reg, std::uint8_t value) noexcept override;
  void set_fast_clock(bool fast) noexcept override { chip_.set_fast_clock(fast); }
  [[nodiscard]] std::string_view name() const noexcept override { return chip_.name(); }

  [[nodiscard]] std::size_t applied() const noexcept { return next_; }

 private:
  struct Action {
    std::int64_t at_ns;
    hil_sim::FaultEvent fault;
    bool begins;  // false: the end of a fault that lasts
  };
  void apply_due() noexcept;
  void apply(const Action& a) noexcept;

  hil_sim::SimMpu9250& chip_;
  const firmware::Clock& clock_;
  std::vector<Action> actions_;  // sorted by time, built once
  std::size_t next_ = 0;
};

}  // namespace orbitmon::orbitmond
