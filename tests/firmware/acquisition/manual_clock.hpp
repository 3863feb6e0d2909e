#pragma once
// Virtual time for acquisition tests: sleep_until jumps straight to the deadline, so a loop runs
// as fast as the CPU allows with results identical to real time. One late wake-up can be
// scheduled to provoke missed deadlines and FIFO overflows.

#include <algorithm>
#include <atomic>
#include <cstdint>

#include "orbitmon/firmware/clock.hpp"

namespace orbitmon::firmware::testing {

class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::int64_t start_ns = 5'000'000'000) : now_(start_ns) {}

  [[nodiscard]] std::int64_t now_ns() const noexcept override {
    return now_.load(std::memory_order_relaxed);
  }
  void sleep_until(std::int64_t t_ns) noexcept override {
    std::int64_t t = std::max(now_ns(), t_ns);
    if (oversleep_ns_ > 0 && t >= oversleep_at_ns_) {
      t += oversleep_ns_;
      oversleep_ns_ = 0;
    }
    now_.store(t, std::memory_order_relaxed);
  }

  // The first sleep ending at or after `at_ns` ends `extra_ns` late.
  void oversleep_once(std::int64_t at_ns, std::int64_t extra_ns) {
    oversleep_at_ns_ = at_ns;
    oversleep_ns_ = extra_ns;
  }

 private:
  std::atomic<std::int64_t> now_;
  std::int64_t oversleep_at_ns_ = 0;
  std::int64_t oversleep_ns_ = 0;
};

}  // namespace orbitmon::firmware::testing
