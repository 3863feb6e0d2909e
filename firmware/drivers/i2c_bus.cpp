#include "i2c_bus.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <system_error>

namespace orbitmon::firmware {

namespace {

constexpr std::size_t kI2cDevMaxMessage = 8192;  // i2cdev_ioctl_rdwr refuses longer messages

// Adapters report a missing acknowledge as ENXIO or EREMOTEIO (Documentation/i2c/fault-codes).
BusError classify(int err) noexcept {
  return (err == ENXIO || err == EREMOTEIO) ? BusError::nack : BusError::io;
}

std::string bus_name(const I2cConfig& c) {
  char address[8];
  std::snprintf(address, sizeof address, "0x%02X", static_cast<unsigned>(c.address));
  return "i2c:" + c.path + "@" + address;
}

}  // namespace

I2cBus::I2cBus(I2cConfig config) : config_(std::move(config)), name_(bus_name(config_)) {
  if (config_.address > 0x7F) {
    throw std::invalid_argument(name_ + ": address must be a 7-bit address (0x68 or 0x69)");
  }
  if (config_.max_read_bytes == 0 || config_.max_read_bytes > kI2cDevMaxMessage) {
    throw std::invalid_argument(name_ + ": max_read_bytes must be 1.." +
                                std::to_string(kI2cDevMaxMessage));
  }
  fd_ = ::open(config_.path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    throw std::runtime_error("I2C adapter " + config_.path +
                             ": cannot open: " + std::generic_category().message(errno));
  }
}

I2cBus::~I2cBus() {
  if (fd_ >= 0) ::close(fd_);
}

BusError I2cBus::read(std::uint8_t reg, std::uint8_t* data, std::size_t n) noexcept {
  if (fd_ < 0) return BusError::closed;
  if (n == 0) return BusError::none;
  if (n > config_.max_read_bytes) return BusError::io;
  std::uint8_t address = reg;
  i2c_msg msgs[2] = {
      {config_.address, 0, 1, &address},
      {config_.address, I2C_M_RD, static_cast<std::uint16_t>(n), data},
  };
  i2c_rdwr_ioctl_data transfer{msgs, 2};
  const int done = ::ioctl(fd_, I2C_RDWR, &transfer);
  if (done == 2) return BusError::none;
  return done < 0 ? classify(errno) : BusError::io;
}

BusError I2cBus::write(std::uint8_t reg, std::uint8_t value) noexcept {
  if (fd_ < 0) return BusError::closed;
  std::uint8_t frame[2] = {reg, value};
  i2c_msg msg{config_.address, 0, 2, frame};
  i2c_rdwr_ioctl_data transfer{&msg, 1};
  const int done = ::ioctl(fd_, I2C_RDWR, &transfer);
  if (done == 1) return BusError::none;
  return done < 0 ? classify(errno) : BusError::io;
}

}  // namespace orbitmon::firmware
