#include "device_counters.hpp"

namespace orbitmon::hil_sim::stress {

std::optional<DeviceCounters> read_counters(runner::ModbusConnection& link) {
  const auto r = link.read_block(modbus_map::Block::counters);
  if (!r) return std::nullopt;
  const auto u = [&r](const char* name) { return static_cast<std::uint32_t>(r->number(name)); };
  DeviceCounters c;
  c.frames_processed = u("frames_processed");
  c.frames_dropped = u("frames_dropped");
  c.fifo_overflows = u("fifo_overflows");
  c.missed_deadlines = u("missed_deadlines");
  c.missing_samples = u("missing_samples");
  c.state_saves = u("state_saves");
  c.uptime_s = u("uptime_s");
  c.modbus_requests = u("modbus_requests");
  c.modbus_exceptions = u("modbus_exceptions");
  c.modbus_bad_frames = u("modbus_bad_frames");
  c.connections_accepted = u("connections_accepted");
  c.connections_closed_idle = u("connections_closed_idle");
  c.connections_closed_for_new = u("connections_closed_for_new");
  c.connections_refused = u("connections_refused");
  c.writes_refused = u("writes_refused");
  c.connections_active = u("connections_active");
  c.frames_published_late = u("frames_published_late");
  return c;
}

}  // namespace orbitmon::hil_sim::stress
