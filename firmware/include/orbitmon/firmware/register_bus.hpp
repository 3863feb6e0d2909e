#pragma once
// The seam between the MPU-9250 driver and the hardware (DESIGN.md §1, §10): a register
// accessor. Linux spidev and i2c-dev implement it on the device; hil_sim's simulated chip
// implements it in tests and in the `sim` backend. Nothing above this interface knows which.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace orbitmon::firmware {

enum class BusError : std::uint8_t {
  none = 0,
  io,      // the transfer failed (ioctl error, short transfer)
  nack,    // I2C: no acknowledge (chip absent or busy)
  closed,  // the device node is not open
};

[[nodiscard]] std::string_view to_string(BusError e) noexcept;

class RegisterBus {
 public:
  virtual ~RegisterBus() = default;

  // Burst read of n bytes starting at register `reg`. The chip auto-increments the address,
  // except for FIFO_R_W, where a burst pops n bytes from the FIFO. Real-time safe: no allocation,
  // no exceptions, bounded time.
  virtual BusError read(std::uint8_t reg, std::uint8_t* data, std::size_t n) noexcept = 0;

  // Single register write.
  virtual BusError write(std::uint8_t reg, std::uint8_t value) noexcept = 0;

  // SPI: the MPU-9250 takes configuration writes at ≤ 1 MHz but sensor/FIFO reads at up to
  // 20 MHz. The driver says which phase it is in; buses without such a distinction ignore it.
  virtual void set_fast_clock(bool fast) noexcept { (void)fast; }

  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
};

}  // namespace orbitmon::firmware
