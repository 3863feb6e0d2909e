#pragma once
// A clock the test moves by hand: time passes only when the test says so.

#include <algorithm>
#include <cstdint>

#include "orbitmon/firmware/clock.hpp"

namespace orbitmon::firmware::testing {

class ManualClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const noexcept override { return now_; }
  void sleep_until(std::int64_t t_ns) noexcept override { now_ = std::max(now_, t_ns); }
  void advance_ns(std::int64_t dt_ns) noexcept { now_ += dt_ns; }
  void advance_ms(std::int64_t dt_ms) noexcept { now_ += dt_ms * 1'000'000; }

 private:
  std::int64_t now_ = 0;
};

}  // namespace orbitmon::firmware::testing
