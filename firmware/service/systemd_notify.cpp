#include "service/systemd_notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <string>

namespace orbitmon::firmware {

SystemdNotifier::SystemdNotifier() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    watchdog_interval_ = std::chrono::microseconds(usec / 2);
  }
}

void SystemdNotifier::send(std::string_view message) const {
  const std::string text(message);
  (void)sd_notify(0, text.c_str());  // best effort: nothing useful to do if systemd is gone
}

// STATUS= is one line: a newline would start a new assignment.
static std::string one_line(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

void SystemdNotifier::ready(std::string_view status) const {
  send("READY=1\nSTATUS=" + one_line(status));
}

void SystemdNotifier::status(std::string_view status) const {
  send("STATUS=" + one_line(status));
}

void SystemdNotifier::reloading() const {
  send("RELOADING=1");
}

void SystemdNotifier::watchdog() const {
  send("WATCHDOG=1");
}

void SystemdNotifier::stopping(std::string_view status) const {
  send("STOPPING=1\nSTATUS=" + one_line(status));
}

}  // namespace orbitmon::firmware
