#pragma once
// sd_notify(3) for Type=notify: READY=1, WATCHDOG=1, STOPPING=1, STATUS=... through libsystemd.
// Without NOTIFY_SOCKET (started by hand) every call is a no-op.

#include <chrono>
#include <optional>
#include <string_view>

namespace orbitmon::firmware {

class SystemdNotifier {
 public:
  // Reads WATCHDOG_USEC / WATCHDOG_PID (sd_watchdog_enabled) once.
  SystemdNotifier();

  void ready(std::string_view status) const;
  void status(std::string_view status) const;
  void watchdog() const;
  void stopping(std::string_view status) const;
  // SIGHUP: RELOADING=1 now, ready() again when the reload is done.
  void reloading() const;

  // How often to send WATCHDOG=1: half the unit's WatchdogSec, or nullopt when not supervised.
  [[nodiscard]] std::optional<std::chrono::microseconds> watchdog_interval() const noexcept {
    return watchdog_interval_;
  }

 private:
  void send(std::string_view message) const;
  std::optional<std::chrono::microseconds> watchdog_interval_;
};

}  // namespace orbitmon::firmware
