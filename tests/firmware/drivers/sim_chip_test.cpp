// hil_sim's MPU-9250 on its own, register by register: reset values, the sample clock with its
// error, FIFO filling, both overflow modes, count latching, quantisation and the bus flavours.
// The driver tests rely on these semantics being the chip's.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "mpu9250_registers.hpp"
#include "orbitmon/hil_sim/chip_signal.hpp"
#include "orbitmon/hil_sim/sim_mpu9250.hpp"
#include "ramp_signal.hpp"
#include "test_clock.hpp"

namespace orbitmon::hil_sim {
namespace {

using firmware::BusError;
using firmware::mpu9250::address;
using firmware::mpu9250::Register;
using firmware::testing::ManualClock;
using firmware::testing::RampSignal;

constexpr std::int64_t kMs = 1'000'000;

class Chip {
 public:
  explicit Chip(SimMpu9250Options options = {}, ChipSignal* signal = nullptr)
      : ramp_(options.clock_error), chip(clock, signal ? *signal : ramp_, options) {
    clock.advance_ms(2);  // past the power-on busy time
  }

  std::uint8_t get(Register r) {
    std::uint8_t v = 0;
    EXPECT_EQ(chip.read(address(r), &v, 1), BusError::none);
    return v;
  }
  void set(Register r, std::uint8_t v) { EXPECT_EQ(chip.write(address(r), v), BusError::none); }
  std::uint16_t count() {
    std::uint8_t b[2] = {};
    EXPECT_EQ(chip.read(address(Register::FIFO_COUNTH), b, 2), BusError::none);
    return static_cast<std::uint16_t>((b[0] << 8) | b[1]);
  }
  std::vector<std::uint8_t> drain(std::size_t n) {
    std::vector<std::uint8_t> out(n);
    EXPECT_EQ(chip.read(address(Register::FIFO_R_W), out.data(), n), BusError::none);
    return out;
  }
  // The driver's configuration: 8 kHz samples, 4 kHz accelerometer, ACCEL + TEMP in the FIFO.
  void configure_fifo(bool stop_when_full) {
    set(Register::CONFIG, static_cast<std::uint8_t>((stop_when_full ? 0x40 : 0x00) | 0x07));
    set(Register::ACCEL_CONFIG, 0x18);
    set(Register::ACCEL_CONFIG2, 0x08);
    set(Register::FIFO_EN, 0x88);
    set(Register::USER_CTRL, 0x44);  // FIFO_EN | FIFO_RST
  }

  ManualClock clock;

 private:
  RampSignal ramp_;

 public:
  SimMpu9250 chip;
};

std::int16_t be16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((p[0] << 8) | p[1]));
}

TEST(SimChip, ResetValuesAreTheDatasheets) {
  Chip c;
  EXPECT_EQ(c.get(Register::WHO_AM_I), 0x71);
  EXPECT_EQ(c.get(Register::PWR_MGMT_1), 0x01);
  for (Register r : {Register::CONFIG, Register::ACCEL_CONFIG, Register::FIFO_EN,
                     Register::USER_CTRL, Register::INT_ENABLE, Register::PWR_MGMT_2}) {
    EXPECT_EQ(c.get(r), 0x00);
  }
}

TEST(SimChip, HardResetIsBusyThenRestoresDefaults) {
  Chip c;
  c.set(Register::ACCEL_CONFIG, 0x18);
  c.set(Register::PWR_MGMT_1, 0x80);
  EXPECT_EQ(c.get(Register::PWR_MGMT_1), 0x81) << "H_RESET reads 1 until the reset is done";
  c.set(Register::ACCEL_CONFIG, 0x18);  // lost: the chip is still resetting
  c.clock.advance_ms(2);
  EXPECT_EQ(c.get(Register::PWR_MGMT_1), 0x01);
  EXPECT_EQ(c.get(Register::ACCEL_CONFIG), 0x00);
}

TEST(SimChip, FifoFillsAtEightKilohertzWithTheChipsClockError) {
  for (double error : {0.0, 0.01, -0.01}) {
    Chip c({.clock_error = error});
    c.configure_fifo(true);
    std::size_t bytes = 0;
    for (int ms = 0; ms < 1000; ++ms) {
      c.clock.advance_ms(1);
      const std::uint16_t n = c.count();
      bytes += n;
      (void)c.drain(n);
    }
    EXPECT_NEAR(static_cast<double>(bytes / 8), 8000.0 * (1.0 + error), 1.0) << error;
  }
}

TEST(SimChip, EachAccelerometerValueAppearsInTwoConsecutiveRecords) {
  Chip c;
  c.configure_fifo(true);
  c.clock.advance_ms(2);
  const std::uint16_t n = c.count();
  ASSERT_EQ(n % 8, 0);
  ASSERT_GE(n, 128);
  const std::vector<std::uint8_t> bytes = c.drain(n);
  // Find the pair phase from the first change, then every pair must match.
  std::size_t start = 0;
  while (start + 1 < n / 8 && be16(&bytes[8 * start]) == be16(&bytes[8 * (start + 1)])) ++start;
  start = (start + 1) % 2;
  for (std::size_t r = start; r + 1 < n / 8; r += 2) {
    EXPECT_EQ(be16(&bytes[8 * r]), be16(&bytes[8 * (r + 1)])) << r;
    EXPECT_EQ(be16(&bytes[8 * r + 6]), 1335) << "temperature slot";
  }
}

TEST(SimChip, StopWhenFullKeepsTheOldestAndFlagsOverflow) {
  Chip c;
  c.configure_fifo(true);
  c.clock.advance_ns(500'000);
  std::uint8_t first[8] = {};
  {
    std::vector<std::uint8_t> peek = c.drain(8);  // the very first record
    std::copy(peek.begin(), peek.end(), first);
  }
  c.set(Register::USER_CTRL, 0x44);
  const std::int16_t x_at_reset = be16(first);
  c.clock.advance_ms(20);
  EXPECT_EQ(c.count(), 512);
  const std::uint8_t status = c.get(Register::INT_STATUS);
  EXPECT_TRUE(status & 0x10) << "FIFO_OFLOW_INT";
  EXPECT_FALSE(c.get(Register::INT_STATUS) & 0x10) << "cleared by reading INT_STATUS";
  const std::vector<std::uint8_t> kept = c.drain(8);
  // The oldest record is from just after the reset, not 20 ms later.
  EXPECT_LE(firmware::testing::ramp_step(x_at_reset, be16(kept.data())), 4);
}

TEST(SimChip, StreamModeDropsTheOldest) {
  Chip c;
  c.configure_fifo(false);
  c.clock.advance_ns(250'000);
  const std::int16_t x_early = be16(c.drain(8).data());
  c.set(Register::USER_CTRL, 0x44);
  c.clock.advance_ms(20);
  EXPECT_EQ(c.count(), 512);
  EXPECT_TRUE(c.get(Register::INT_STATUS) & 0x10);
  const std::int16_t x_oldest = be16(c.drain(8).data());
  // 20 ms = 80 samples later, minus the 32 samples the FIFO holds.
  EXPECT_NEAR(firmware::testing::ramp_step(x_early, x_oldest), 80 - 32, 2);
}

TEST(SimChip, CountLatchesOnTheHighByteAndAnEmptyFifoRepeatsItsLastByte) {
  Chip c;
  c.configure_fifo(true);
  c.clock.advance_ms(1);
  EXPECT_EQ(c.count(), 64);
  c.clock.advance_ms(1);
  EXPECT_EQ(c.get(Register::FIFO_COUNTL), 64) << "FIFO_COUNTL alone returns the latched value";
  const std::uint16_t n = c.count();
  EXPECT_EQ(n, 128);
  const std::vector<std::uint8_t> all = c.drain(n);
  const std::vector<std::uint8_t> more = c.drain(3);
  EXPECT_EQ(more, std::vector<std::uint8_t>(3, all.back()));
}

TEST(SimChip, QuantisesAtTheSelectedFullScaleAndSaturates) {
  ConstantSignal one_g({kStandardGravity_m_s2, 20.0 * kStandardGravity_m_s2, 0.0}, 25.0);
  Chip c({}, &one_g);
  c.configure_fifo(true);
  c.clock.advance_ms(1);
  std::uint8_t a[8] = {};
  ASSERT_EQ(c.chip.read(address(Register::ACCEL_XOUT_H), a, 8), BusError::none);
  EXPECT_EQ(be16(a), 2048);       // ±16 g: 2048 LSB/g
  EXPECT_EQ(be16(a + 2), 32767);  // 20 g clamps
  EXPECT_EQ(be16(a + 6), 1335);   // TEMP_OUT = (25 - 21) · 333.87
  c.set(Register::ACCEL_CONFIG, 0x00);
  c.clock.advance_ms(1);
  ASSERT_EQ(c.chip.read(address(Register::ACCEL_XOUT_H), a, 2), BusError::none);
  EXPECT_EQ(be16(a), 16384);  // ±2 g
}

TEST(SimChip, SpiWritesAtTheFastClockAreViolations) {
  Chip c;
  c.chip.set_fast_clock(true);
  EXPECT_EQ(c.chip.write(address(Register::ACCEL_CONFIG), 0x18), BusError::none);
  std::uint8_t v = 0;
  EXPECT_EQ(c.chip.read(address(Register::ACCEL_CONFIG), &v, 1), BusError::none);
  EXPECT_EQ(v, 0xFF) << "configuration registers are not specified above 1 MHz";
  std::uint8_t count[2] = {};
  EXPECT_EQ(c.chip.read(address(Register::FIFO_COUNTH), count, 2), BusError::none);
  EXPECT_EQ(c.chip.stats().clock_violations, 2u);
  c.chip.set_fast_clock(false);
  EXPECT_EQ(c.get(Register::ACCEL_CONFIG), 0x00) << "the fast write went nowhere";
}

TEST(SimChip, BusFlavoursDifferWhenTheChipIsAbsent) {
  Chip spi({.flavor = SimBusFlavor::spi});
  spi.chip.unplug();
  std::uint8_t v = 0;
  EXPECT_EQ(spi.chip.read(address(Register::WHO_AM_I), &v, 1), BusError::none);
  EXPECT_EQ(v, 0xFF) << "SPI: nothing drives MISO, no acknowledge to miss";

  Chip i2c({.flavor = SimBusFlavor::i2c});
  i2c.chip.unplug();
  EXPECT_EQ(i2c.chip.read(address(Register::WHO_AM_I), &v, 1), BusError::nack);
  EXPECT_EQ(i2c.chip.write(address(Register::PWR_MGMT_1), 0x80), BusError::nack);
  i2c.chip.replug();
  i2c.clock.advance_ms(2);
  EXPECT_EQ(i2c.get(Register::WHO_AM_I), 0x71);
  EXPECT_EQ(i2c.chip.stats().power_ons, 2u);
}

TEST(SimChip, I2cAdapterLimitAndInterfaceDisable) {
  Chip c({.flavor = SimBusFlavor::i2c, .i2c_max_read_bytes = 32});
  std::array<std::uint8_t, 33> buf{};
  EXPECT_EQ(c.chip.read(address(Register::FIFO_R_W), buf.data(), 33), BusError::io);
  EXPECT_EQ(c.chip.read(address(Register::FIFO_R_W), buf.data(), 32), BusError::none);
  EXPECT_EQ(c.chip.stats().oversize_reads, 1u);
  c.set(Register::USER_CTRL, 0x10);  // I2C_IF_DIS
  EXPECT_TRUE(c.chip.i2c_locked_out());
  std::uint8_t v = 0;
  EXPECT_EQ(c.chip.read(address(Register::WHO_AM_I), &v, 1), BusError::nack);
}

TEST(SimChip, TheReadFlagIsTheAdaptersJob) {
  Chip c;
  std::uint8_t v = 0;
  EXPECT_EQ(c.chip.read(address(Register::WHO_AM_I) | 0x80, &v, 1), BusError::io);
  EXPECT_EQ(c.chip.stats().bad_addresses, 1u);
}

TEST(SimChip, InjectedFailuresAreDeterministic) {
  Chip c;
  c.chip.fail_next_transfers(2, BusError::nack);
  std::uint8_t v = 0;
  EXPECT_EQ(c.chip.read(address(Register::WHO_AM_I), &v, 1), BusError::nack);
  EXPECT_EQ(c.chip.write(address(Register::CONFIG), 0), BusError::nack);
  EXPECT_EQ(c.chip.read(address(Register::WHO_AM_I), &v, 1), BusError::none);
  c.chip.set_who_am_i(0x68);
  EXPECT_EQ(c.get(Register::WHO_AM_I), 0x68);
}

TEST(SimChip, LongSilenceCostsBoundedWork) {
  Chip c;
  c.configure_fifo(false);
  c.clock.advance_ns(3600LL * 1000 * kMs);  // an hour unread
  EXPECT_EQ(c.count(), 512);
  EXPECT_LT(c.chip.stats().fifo_records, 5000u);
}

}  // namespace
}  // namespace orbitmon::hil_sim
