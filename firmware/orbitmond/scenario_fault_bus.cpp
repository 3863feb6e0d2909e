#include "scenario_fault_bus.hpp"

#include <algorithm>
#include <cmath>

namespace orbitmon::orbitmond {

namespace {
std::int64_t to_ns(double s) {
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}
}  // namespace

ScenarioFaultBus::ScenarioFaultBus(hil_sim::SimMpu9250& chip, const firmware::Clock& clock,
                                   std::int64_t origin_ns,
                                   const std::vector<hil_sim::FaultEvent>& faults)
    : chip_(chip), clock_(clock) {
  using hil_sim::FaultKind;
  for (const hil_sim::FaultEvent& f : faults) {
    if (f.kind == FaultKind::saturation) continue;  // part of the signal
    actions_.push_back({origin_ns + to_ns(f.time_s), f, true});
    const bool lasts = f.kind == FaultKind::chip_unplug || f.kind == FaultKind::stuck_data ||
                       (f.kind == FaultKind::bus_errors && f.count == 0);
    if (lasts) actions_.push_back({origin_ns + to_ns(f.end_s()), f, false});
  }
  std::stable_sort(actions_.begin(), actions_.end(),
                   [](const Action& a, const Action& b) { return a.at_ns < b.at_ns; });
}

void ScenarioFaultBus::apply(const Action& a) noexcept {
  using hil_sim::FaultKind;
  const hil_sim::FaultEvent& f = a.fault;
  switch (f.kind) {
    case FaultKind::bus_errors:
      if (f.count > 0) {
        chip_.fail_next_transfers(f.count, f.error);
      } else {
        chip_.set_transfer_error_probability(a.begins ? f.rate : 0.0, f.error);
      }
      break;
    case FaultKind::chip_unplug:
      if (a.begins) {
        chip_.unplug();
      } else {
        chip_.replug();
      }
      break;
    case FaultKind::stuck_data:
      chip_.set_stuck(a.begins);
      break;
    case FaultKind::fifo_overflow:
      chip_.force_fifo_overflow();
      break;
    case FaultKind::saturation:
      break;
  }
}

void ScenarioFaultBus::apply_due() noexcept {
  if (next_ == actions_.size()) return;
  const std::int64_t now = clock_.now_ns();
  while (next_ < actions_.size() && actions_[next_].at_ns <= now) apply(actions_[next_++]);
}

firmware::BusError ScenarioFaultBus::read(std::uint8_t reg, std::uint8_t* data,
                                          std::size_t n) noexcept {
  apply_due();
  return chip_.read(reg, data, n);
}

firmware::BusError ScenarioFaultBus::write(std::uint8_t reg, std::uint8_t value) noexcept {
  apply_due();
  return chip_.write(reg, value);
}

}  // namespace orbitmon::orbitmond
