#include "orbitmon/hil_sim/virtual_clock.hpp"

#include <algorithm>

namespace orbitmon::hil_sim {

std::int64_t VirtualClock::now_ns() const noexcept {
  return now_.load(std::memory_order_acquire);
}

std::int64_t VirtualClock::horizon_ns() const noexcept {
  return horizon_.load(std::memory_order_acquire);
}

std::int64_t VirtualClock::raise_to(std::int64_t t_ns) noexcept {
  std::int64_t current = now_.load(std::memory_order_relaxed);
  while (current < t_ns && !now_.compare_exchange_weak(current, t_ns, std::memory_order_acq_rel,
                                                       std::memory_order_relaxed)) {
  }
  return std::max(current, t_ns);
}

void VirtualClock::sleep_until(std::int64_t t_ns) noexcept {
  for (;;) {
    const std::int64_t horizon = horizon_.load(std::memory_order_acquire);
    if (t_ns <= horizon) {
      raise_to(t_ns);
      return;
    }
    // Time flows up to the gate, then the sleeper waits for the gate to move.
    raise_to(horizon);
    horizon_.wait(horizon, std::memory_order_acquire);
  }
}

void VirtualClock::advance_by(std::int64_t dt_ns) noexcept {
  if (dt_ns <= 0) return;
  const std::int64_t now = now_ns();
  sleep_until(now > kNoHorizon - dt_ns ? kNoHorizon : now + dt_ns);
}

void VirtualClock::set_horizon(std::int64_t t_ns) noexcept {
  horizon_.store(t_ns, std::memory_order_release);
  horizon_.notify_all();
}

}  // namespace orbitmon::hil_sim
