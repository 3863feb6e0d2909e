#pragma once
// SIGTERM, SIGINT and SIGHUP as events for the main thread, through signalfd: the signals are
// blocked in every thread (construct this before starting any thread, so they inherit the mask)
// and read synchronously, so no handler runs in the middle of anything.

#include <signal.h>

#include <chrono>
#include <optional>

namespace orbitmon::firmware {

class SignalWatch {
 public:
  // Blocks the signals and opens the signalfd. Throws std::system_error.
  SignalWatch();
  ~SignalWatch();  // closes the fd and restores the previous mask
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;

  // The next pending signal number, waiting at most `timeout`; nullopt on timeout.
  [[nodiscard]] std::optional<int> wait(std::chrono::milliseconds timeout) const;

 private:
  int fd_ = -1;
  sigset_t previous_{};
};

}  // namespace orbitmon::firmware
