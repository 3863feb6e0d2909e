#pragma once
// Where the samples come from: a clock and an AccelSource (the MPU-9250 driver over some bus),
// built from the config at start-up. The Linux backends (SPI, I2C) live here; the simulated one
// is built by orbitmond's main, the only place allowed to include hil_sim (DESIGN.md §2).

#include <cstdint>
#include <memory>
#include <string>

#include "mpu9250_driver.hpp"
#include "orbitmon/firmware/accel_source.hpp"
#include "orbitmon/firmware/clock.hpp"
#include "service/service_config.hpp"

namespace orbitmon::firmware {

class SensorBackend {
 public:
  virtual ~SensorBackend() = default;

  [[nodiscard]] virtual Clock& clock() noexcept = 0;
  [[nodiscard]] virtual AccelSource& source() noexcept = 0;
  // The driver's state, safe from any thread.
  [[nodiscard]] virtual DriverStatus driver_status() const noexcept = 0;
  // One line for the log and systemd's STATUS: what is measured through what.
  [[nodiscard]] virtual std::string description() const = 0;
  // The Clock time reports count from (a simulation's scenario time zero).
  [[nodiscard]] virtual std::int64_t origin_ns() const noexcept = 0;

  // Virtual time (no-ops on a real clock). The processing thread says how far it got, or that it
  // has nothing to do; the main thread caps time at the end of the run, and lifts every limit for
  // shutdown. Time may run ahead of processing by less than the frame pool holds, so pacing never
  // drops a frame — and never changes a result, which depends on virtual time alone.
  [[nodiscard]] virtual bool virtual_time() const noexcept { return false; }
  // Time runs in step with the wall clock (real time, or virtual time paced by --speed), so how
  // late a result is published means something to a polling client.
  [[nodiscard]] virtual bool wall_paced() const noexcept { return true; }
  virtual void frames_consumed_until(std::int64_t t_ns) noexcept { (void)t_ns; }
  virtual void processing_idle() noexcept {}
  virtual void limit_time_to(std::int64_t t_ns) noexcept { (void)t_ns; }
  virtual void release_time() noexcept {}

  // Main thread, a few times a second: housekeeping outside the real-time loop.
  virtual void poll() noexcept {}
  // Extra state for the log (e.g. the data-ready line's edge rate); empty if none.
  [[nodiscard]] virtual std::string extra_status() const { return {}; }
};

// Opens the SPI or I2C device (and the data-ready line when enabled) for config.backend spi/i2c.
// Throws std::runtime_error naming the device and the system error.
[[nodiscard]] std::unique_ptr<SensorBackend> make_linux_backend(const ServiceConfig& config);

}  // namespace orbitmon::firmware
