// MonotonicClock: CLOCK_MONOTONIC with absolute-time sleeps, so a periodic loop's wake-ups do
// not accumulate drift (DESIGN.md §4, §6).
#include <cerrno>
#include <ctime>

#include "orbitmon/firmware/clock.hpp"

namespace orbitmon::firmware {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
}

std::int64_t MonotonicClock::now_ns() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void MonotonicClock::sleep_until(std::int64_t t_ns) noexcept {
  if (t_ns <= 0) return;  // CLOCK_MONOTONIC is past it already; tv_nsec must not go negative
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(t_ns / kNsPerS);
  deadline.tv_nsec = static_cast<long>(t_ns % kNsPerS);
  // clock_nanosleep returns the error number; a signal interrupts it with EINTR, and an absolute
  // deadline can simply be slept on again.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

}  // namespace orbitmon::firmware
