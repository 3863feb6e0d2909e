#pragma once
// RegisterBus over Linux i2c-dev: every access is one I2C_RDWR combined transfer (register
// address write, repeated start, read), so no other master can slip in between. At 400 kHz I2C
// cannot carry the 8 kHz FIFO (DESIGN.md §4): this bus is for bring-up and slow configurations.

#include <cstddef>
#include <cstdint>
#include <string>

#include "orbitmon/firmware/register_bus.hpp"

namespace orbitmon::firmware {

struct I2cConfig {
  std::string path = "/dev/i2c-1";
  std::uint16_t address = 0x68;  // 0x68 with AD0 low, 0x69 with AD0 high
  // Longest read message the adapter takes. Many adapters cap messages (i2c-dev itself at 8192);
  // pass the same value to Mpu9250Config::max_read_bytes.
  std::size_t max_read_bytes = 32;
};

class I2cBus final : public RegisterBus {
 public:
  // Opens the adapter. Throws std::runtime_error naming the path and the system error,
  // std::invalid_argument for an address outside 7 bits or a zero read limit.
  explicit I2cBus(I2cConfig config);
  ~I2cBus() override;
  I2cBus(const I2cBus&) = delete;
  I2cBus& operator=(const I2cBus&) = delete;

  // Reads longer than max_read_bytes() fail with BusError::io without touching the bus.
  BusError read(std::uint8_t reg, std::uint8_t* data, std::size_t n) noexcept override;
  BusError write(std::uint8_t reg, std::uint8_t value) noexcept override;
  [[nodiscard]] std::string_view name() const noexcept override { return name_; }
  [[nodiscard]] std::size_t max_read_bytes() const noexcept { return config_.max_read_bytes; }

 private:
  I2cConfig config_;
  std::string name_;
  int fd_ = -1;
};

}  // namespace orbitmon::firmware
