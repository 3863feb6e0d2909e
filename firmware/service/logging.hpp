#pragma once
// The service's log: spdlog's default logger, to the journal (native fields, priorities) when
// stderr is connected to journald, else to stderr with time stamps. Only the main thread logs;
// the acquisition and processing threads count and publish instead (DESIGN.md §6).

#include <spdlog/spdlog.h>

#include "service/service_config.hpp"

namespace orbitmon::firmware {

// Installs the default logger "orbitmond" at `level`. Call once at start-up, before any thread.
void init_logging(LogLevel level);
void set_log_level(LogLevel level);
[[nodiscard]] spdlog::level::level_enum to_spdlog(LogLevel level) noexcept;

}  // namespace orbitmon::firmware
