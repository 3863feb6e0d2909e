#include "spidev_bus.hpp"

#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "mpu9250_registers.hpp"

namespace orbitmon::firmware {

namespace {

[[noreturn]] void fail(const std::string& path, const char* what, int err) {
  throw std::runtime_error("SPI device " + path + ": " + what + ": " +
                           std::generic_category().message(err));
}

}  // namespace

SpidevBus::SpidevBus(SpidevConfig config)
    : config_(std::move(config)), name_("spidev:" + config_.path) {
  if (config_.mode != SPI_MODE_0 && config_.mode != SPI_MODE_3) {
    throw std::invalid_argument("SPI device " + config_.path + ": mode " +
                                std::to_string(config_.mode) +
                                " is not supported by the MPU-9250 (use 0 or 3)");
  }
  if (config_.config_clock_hz == 0 || config_.data_clock_hz == 0) {
    throw std::invalid_argument("SPI device " + config_.path + ": clock rates must be > 0 Hz");
  }
  fd_ = ::open(config_.path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) fail(config_.path, "cannot open", errno);
  const std::uint8_t mode = config_.mode;
  const std::uint8_t bits = 8;
  const std::uint32_t speed = config_.config_clock_hz;
  if (::ioctl(fd_, SPI_IOC_WR_MODE, &mode) < 0 ||
      ::ioctl(fd_, SPI_IOC_WR_BITS_PER_WORD, &bits) < 0 ||
      ::ioctl(fd_, SPI_IOC_WR_MAX_SPEED_HZ, &speed) < 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    fail(config_.path, "cannot set mode, word size or clock", err);
  }
  speed_hz_ = config_.config_clock_hz;
}

SpidevBus::~SpidevBus() {
  if (fd_ >= 0) ::close(fd_);
}

void SpidevBus::set_fast_clock(bool fast) noexcept {
  speed_hz_ = fast ? config_.data_clock_hz : config_.config_clock_hz;
}

// Address byte then n data bytes in one chip-select assertion; the data lands in `data` directly.
BusError SpidevBus::read(std::uint8_t reg, std::uint8_t* data, std::size_t n) noexcept {
  if (fd_ < 0) return BusError::closed;
  if (n == 0) return BusError::none;
  const std::uint8_t address = reg | mpu9250::SPI_READ_FLAG;
  spi_ioc_transfer xfer[2];
  std::memset(xfer, 0, sizeof xfer);
  xfer[0].tx_buf = reinterpret_cast<std::uintptr_t>(&address);
  xfer[0].len = 1;
  xfer[0].speed_hz = speed_hz_;
  xfer[0].bits_per_word = 8;
  xfer[1].rx_buf = reinterpret_cast<std::uintptr_t>(data);
  xfer[1].len = static_cast<std::uint32_t>(n);
  xfer[1].speed_hz = speed_hz_;
  xfer[1].bits_per_word = 8;
  const int done = ::ioctl(fd_, SPI_IOC_MESSAGE(2), xfer);
  return done == static_cast<int>(n + 1) ? BusError::none : BusError::io;
}

BusError SpidevBus::write(std::uint8_t reg, std::uint8_t value) noexcept {
  if (fd_ < 0) return BusError::closed;
  const std::uint8_t frame[2] = {static_cast<std::uint8_t>(reg & ~mpu9250::SPI_READ_FLAG), value};
  spi_ioc_transfer xfer;
  std::memset(&xfer, 0, sizeof xfer);
  xfer.tx_buf = reinterpret_cast<std::uintptr_t>(frame);
  xfer.len = 2;
  xfer.speed_hz = speed_hz_;
  xfer.bits_per_word = 8;
  return ::ioctl(fd_, SPI_IOC_MESSAGE(1), &xfer) == 2 ? BusError::none : BusError::io;
}

}  // namespace orbitmon::firmware
