#pragma once
// RegisterBus over Linux spidev (SPI_IOC_MESSAGE). Thin on purpose (DESIGN.md §4): one message per
// register access, the read flag on the address byte, and two clock rates, because the MPU-9250
// takes configuration at <= 1 MHz but sensor/FIFO reads at up to 20 MHz.

#include <cstdint>
#include <string>

#include "orbitmon/firmware/register_bus.hpp"

namespace orbitmon::firmware {

struct SpidevConfig {
  std::string path = "/dev/spidev0.0";
  std::uint8_t mode = 3;  // SPI mode 0 or 3: the MPU-9250 samples on rising SCLK
  std::uint32_t config_clock_hz = 1'000'000;  // all registers
  std::uint32_t data_clock_hz = 10'000'000;   // sensor, interrupt and FIFO reads
};

class SpidevBus final : public RegisterBus {
 public:
  // Opens and configures the device node. Throws std::runtime_error naming the path and the
  // system error (startup code: DESIGN.md §8), std::invalid_argument for a bad mode or clock.
  explicit SpidevBus(SpidevConfig config);
  ~SpidevBus() override;
  SpidevBus(const SpidevBus&) = delete;
  SpidevBus& operator=(const SpidevBus&) = delete;

  BusError read(std::uint8_t reg, std::uint8_t* data, std::size_t n) noexcept override;
  BusError write(std::uint8_t reg, std::uint8_t value) noexcept override;
  void set_fast_clock(bool fast) noexcept override;
  [[nodiscard]] std::string_view name() const noexcept override { return name_; }

 private:
  SpidevConfig config_;
  std::string name_;
  int fd_ = -1;
  std::uint32_t speed_hz_ = 0;
};

}  // namespace orbitmon::firmware
