#pragma once
// Virtual time for running a scenario faster than real time with the same results as the
// deployed daemon on MonotonicClock.
//
// Semantics:
//  * Time starts at `start_ns` and moves only forward, and only when someone asks: advance_to /
//    advance_by by the owner, or sleep_until, which sets now = max(now, t) at once (a sleeper
//    wakes exactly on time, never late). Nothing advances it in the background.
//  * Every caller of sleep_until advances time. So one thread — the driver, normally the
//    acquisition thread whose absolute-time wake-ups pace the daemon — should be the only one
//    that sleeps on this clock; other threads (processing, network, the test) only read now_ns()
//    or wait on their own queues. With two sleepers each would push time for both: the result is
//    still monotonic and race-free, but the interleaving is no longer deterministic.
//  * Back-pressure (optional): a consumer that must not fall behind sets a horizon. Time never
//    passes the horizon: sleep_until(t) beyond it advances to the horizon and then blocks until
//    the horizon reaches t (or is cleared). This keeps a virtual-time producer from outrunning a
//    real-time consumer, so no frame is dropped that the real clock would have delivered.
//    The owner must keep moving the horizon, or the sleeper waits for ever.
//  * Thread safety: all members may be called from any thread at any time. now_ns() is one
//    acquire load; an advance is a release CAS, so whatever the driver wrote before advancing
//    is visible to a thread that reads the new time. No locks on the fast path.

#include <atomic>
#include <cstdint>
#include <limits>

#include "orbitmon/firmware/clock.hpp"

namespace orbitmon::hil_sim {

class VirtualClock final : public firmware::Clock {
 public:
  static constexpr std::int64_t kNoHorizon = std::numeric_limits<std::int64_t>::max();

  explicit VirtualClock(std::int64_t start_ns = 0) noexcept : now_(start_ns) {}

  [[nodiscard]] std::int64_t now_ns() const noexcept override;
  // Advances to max(now, t) instantly (respecting the horizon) and returns.
  void sleep_until(std::int64_t t_ns) noexcept override;

  // The owner's explicit steps; the same rule as sleep_until (monotonic, horizon respected).
  void advance_to(std::int64_t t_ns) noexcept { sleep_until(t_ns); }
  // From the time read at the call; dt_ns < 0 does nothing.
  void advance_by(std::int64_t dt_ns) noexcept;

  // Back-pressure gate: time may not pass t_ns until it moves. Wakes a blocked sleeper.
  void set_horizon(std::int64_t t_ns) noexcept;
  void clear_horizon() noexcept { set_horizon(kNoHorizon); }
  [[nodiscard]] std::int64_t horizon_ns() const noexcept;

 private:
  // now = max(now, t); returns the value after.
  std::int64_t raise_to(std::int64_t t_ns) noexcept;

  std::atomic<std::int64_t> now_;
  std::atomic<std::int64_t> horizon_{kNoHorizon};
};

}  // namespace orbitmon::hil_sim
