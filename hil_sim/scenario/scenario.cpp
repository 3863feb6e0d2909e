#include "orbitmon/hil_sim/scenario.hpp"

namespace orbitmon::hil_sim {

std::string_view to_string(MachineState s) noexcept {
  switch (s) {
    case MachineState::static_:
      return "static";
    case MachineState::running:
      return "running";
    case MachineState::dormant:
      return "dormant";
  }
  return "?";
}

std::string_view to_string(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::bus_errors:
      return "bus_errors";
    case FaultKind::chip_unplug:
      return "chip_unplug";
    case FaultKind::stuck_data:
      return "stuck_data";
    case FaultKind::fifo_overflow:
      return "fifo_overflow";
    case FaultKind::saturation:
      return "saturation";
  }
  return "?";
}

double Segment::end_frequency_hz() const noexcept {
  if (state != MachineState::running) return orbit.frequency_hz;
  return orbit.frequency_hz + orbit.frequency_drift_hz_per_s * (duration_s - transition_s);
}

bool FaultEvent::active_at(double t_s) const noexcept {
  return t_s >= time_s && t_s < end_s();
}

bool FaultEvent::overlaps(double t0_s, double t1_s) const noexcept {
  if (duration_s == 0.0) return time_s >= t0_s && time_s < t1_s;
  return time_s < t1_s && end_s() > t0_s;
}

double Scenario::duration_s() const noexcept {
  return segments.empty() ? 0.0 : segments.back().end_s();
}

}  // namespace orbitmon::hil_sim
