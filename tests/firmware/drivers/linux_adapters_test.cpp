// The Linux adapters' error paths: this machine has no /dev/spidev*, /dev/i2c-*, /dev/gpiochip*
// (DESIGN.md §4), so only construction failures are testable here; they must name what failed.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "data_ready_gpio.hpp"
#include "i2c_bus.hpp"
#include "orbitmon/firmware/register_bus.hpp"
#include "spidev_bus.hpp"

namespace orbitmon::firmware {
namespace {

template <typename F>
std::string error_of(F&& make) {
  try {
    make();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SpidevBus, MissingDeviceNodeIsNamed) {
  const std::string msg = error_of([] { SpidevBus bus({.path = "/nonexistent/spidev9.9"}); });
  EXPECT_NE(msg.find("/nonexistent/spidev9.9"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

TEST(SpidevBus, RefusesModesTheChipDoesNotSupport) {
  EXPECT_THROW(SpidevBus({.path = "/dev/null", .mode = 1}), std::invalid_argument);
}

TEST(I2cBus, MissingAdapterIsNamed) {
  const std::string msg = error_of([] { I2cBus bus({.path = "/nonexistent/i2c-7"}); });
  EXPECT_NE(msg.find("/nonexistent/i2c-7"), std::string::npos) << msg;
  EXPECT_THROW(I2cBus({.path = "/dev/null", .address = 0x80}), std::invalid_argument);
}

TEST(DataReadyGpio, MissingChipIsNamed) {
  const std::string msg =
      error_of([] { DataReadyGpio gpio({.chip = "no-such-gpiochip", .line_offset = 17}); });
  EXPECT_NE(msg.find("no-such-gpiochip line 17"), std::string::npos) << msg;
}

TEST(BusError, HasReadableNames) {
  EXPECT_EQ(to_string(BusError::none), "none");
  EXPECT_EQ(to_string(BusError::nack), "no acknowledge");
  EXPECT_EQ(to_string(BusError::io), "I/O error");
  EXPECT_EQ(to_string(BusError::closed), "device not open");
}

}  // namespace
}  // namespace orbitmon::firmware
