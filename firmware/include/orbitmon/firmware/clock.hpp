#pragma once
// Time for the device side. The daemon as deployed uses the monotonic clock with absolute-time
// sleeps (DESIGN.md §4, §6); tests and scenario runs use hil_sim's virtual clock, which runs
// faster than real time with identical results.

#include <cstdint>

namespace orbitmon::firmware {

class Clock {
 public:
  virtual ~Clock() = default;
  // Nanoseconds on a monotonic time line (CLOCK_MONOTONIC on the device).
  [[nodiscard]] virtual std::int64_t now_ns() const noexcept = 0;
  // Returns at or after t_ns (absolute). Real-time safe.
  virtual void sleep_until(std::int64_t t_ns) noexcept = 0;
};

// CLOCK_MONOTONIC + clock_nanosleep(TIMER_ABSTIME).
class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const noexcept override;
  void sleep_until(std::int64_t t_ns) noexcept override;
};

}  // namespace orbitmon::firmware
