#pragma once
// The counters block (docs/registers.md, "Block counters") in one FC03, decoded by name.

#include <cstdint>
#include <optional>

#include "runner/modbus_connection.hpp"

namespace orbitmon::hil_sim::stress {

struct DeviceCounters {
  std::uint32_t frames_processed = 0;
  std::uint32_t frames_dropped = 0;
  std::uint32_t fifo_overflows = 0;
  std::uint32_t missed_deadlines = 0;
  std::uint32_t missing_samples = 0;
  std::uint32_t state_saves = 0;
  std::uint32_t uptime_s = 0;  // on the daemon's clock: virtual seconds with --virtual-time
  std::uint32_t modbus_requests = 0;
  std::uint32_t modbus_exceptions = 0;
  std::uint32_t modbus_bad_frames = 0;
  std::uint32_t connections_accepted = 0;
  std::uint32_t connections_closed_idle = 0;
  std::uint32_t connections_closed_for_new = 0;
  std::uint32_t connections_refused = 0;
  std::uint32_t writes_refused = 0;
  std::uint32_t connections_active = 0;
  std::uint32_t frames_published_late = 0;  // more than half a frame after the frame's end
};

// nullopt if the read fails (link.last_error() says why).
[[nodiscard]] std::optional<DeviceCounters> read_counters(runner::ModbusConnection& link);

}  // namespace orbitmon::hil_sim::stress
