#pragma once
// A SensorBackend with only what the processing thread uses: frames come straight from the test
// into the pool, and the clock stands wherever the test sets it.

#include <atomic>
#include <cstdint>
#include <span>
#include <string>

#include "orbitmon/firmware/accel_source.hpp"
#include "orbitmon/firmware/clock.hpp"
#include "service/sensor_backend.hpp"

namespace orbitmon::firmware::testing {

class SetClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const noexcept override { return now_.load(); }
  void sleep_until(std::int64_t t_ns) noexcept override { set(t_ns); }
  void set(std::int64_t t_ns) noexcept { now_.store(t_ns); }

 private:
  std::atomic<std::int64_t> now_{0};
};

class SilentSource final : public AccelSource {
 public:
  FifoRead service(std::span<RawAccel>) noexcept override { return {}; }
  [[nodiscard]] double nominal_rate_hz() const noexcept override { return 4000.0; }
};

class PoolOnlyBackend final : public SensorBackend {
 public:
  explicit PoolOnlyBackend(bool wall_paced = true) : wall_paced_(wall_paced) {}
  Clock& clock() noexcept override { return clock_; }
  AccelSource& source() noexcept override { return source_; }
  [[nodiscard]] DriverStatus driver_status() const noexcept override { return {}; }
  [[nodiscard]] std::string description() const override { return "test frames"; }
  [[nodiscard]] std::int64_t origin_ns() const noexcept override { return 0; }
  [[nodiscard]] bool wall_paced() const noexcept override { return wall_paced_; }

  SetClock& set_clock() noexcept { return clock_; }

 private:
  bool wall_paced_;
  SetClock clock_;
  SilentSource source_;
};

}  // namespace orbitmon::firmware::testing
