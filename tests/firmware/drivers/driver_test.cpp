// The MPU-9250 driver against hil_sim's simulated chip. The same suite runs over both bus
// flavours (Zephyr style): SPI (no acknowledge, slow/fast clock, large bursts) and I2C
// (acknowledge, 32-byte adapter limit). A ramp signal numbers every accelerometer sample, so
// "no sample lost, repeated or reordered unless the read that lost it was flagged" is checked
// exactly, not statistically.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "mpu9250_driver.hpp"
#include "mpu9250_registers.hpp"
#include "orbitmon/hil_sim/chip_signal.hpp"
#include "orbitmon/hil_sim/sim_mpu9250.hpp"
#include "ramp_signal.hpp"
#include "test_clock.hpp"

namespace orbitmon::firmware {
namespace {

using hil_sim::SimBusFlavor;
using hil_sim::SimMpu9250;
using hil_sim::SimMpu9250Options;
using mpu9250::address;
using mpu9250::Register;
using testing::ManualClock;
using testing::ramp_step;
using testing::RampSignal;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStepNs = 1 * kMs;  // the acquisition thread's service period here

struct Flavor {
  const char* name;
  SimBusFlavor sim;
  BusKind bus;
  std::size_t max_read_bytes;
};

void PrintTo(const Flavor& f, std::ostream* os) {
  *os << f.name;
}

const Flavor kSpi{"spi", SimBusFlavor::spi, BusKind::spi, 4096};
const Flavor kI2c{"i2c", SimBusFlavor::i2c, BusKind::i2c, 32};

// Clock, signal, chip and driver, plus bookkeeping of everything service() returned.
class Rig {
 public:
  explicit Rig(const Flavor& flavor, SimMpu9250Options options = {},
               hil_sim::ChipSignal* signal = nullptr, Mpu9250Config config = {})
      : ramp_(options.clock_error) {
    options.flavor = flavor.sim;
    config.bus = flavor.bus;
    config.max_read_bytes = flavor.max_read_bytes;
    options.i2c_max_read_bytes = 32;
    chip = std::make_unique<SimMpu9250>(clock, signal ? *signal : ramp_, options);
    driver = std::make_unique<Mpu9250Driver>(*chip, clock, config);
  }

  FifoRead step(std::int64_t dt_ns = kStepNs) {
    clock.advance_ns(dt_ns);
    const FifoRead r = driver->service(buffer_);
    record(r);
    return r;
  }

  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) step();
  }

  // Steps until the driver runs; returns the time it took (ms) or -1 after `limit_ms`.
  int run_until_running(int limit_ms) {
    for (int ms = 1; ms <= limit_ms; ++ms) {
      step();
      if (running()) return ms;
    }
    return -1;
  }

  [[nodiscard]] bool running() const {
    const DriverStatus s = driver->status();
    return s.state == DriverState::fifo_read && s.fault == DriverFault::none;
  }
  [[nodiscard]] std::uint64_t counter(DriverCounter c) const { return driver->counters()[c]; }

  void clear_record() {
    samples.clear();
    flagged_reads = overflow_reads = misaligned_reads = fault_reads = saturated_reads = 0;
    continuity_breaks = 0;
    have_previous_ = false;
  }

  ManualClock clock;
  std::unique_ptr<SimMpu9250> chip;
  std::unique_ptr<Mpu9250Driver> driver;

  std::vector<RawAccel> samples;
  int flagged_reads = 0;
  int overflow_reads = 0;
  int misaligned_reads = 0;
  int fault_reads = 0;
  int saturated_reads = 0;
  // Ramp steps != 1 between samples with no flagged read in between: silent loss or duplication.
  int continuity_breaks = 0;
  bool check_ramp = true;

 private:
  void record(const FifoRead& r) {
    const bool flagged = r.overflow || r.misaligned || r.sensor_fault;
    if (flagged) {
      ++flagged_reads;
      gap_allowed_ = true;
    }
    overflow_reads += r.overflow;
    misaligned_reads += r.misaligned;
    fault_reads += r.sensor_fault;
    saturated_reads += r.saturated;
    for (std::size_t i = 0; i < r.samples; ++i) {
      const RawAccel& a = buffer_[i];
      if (check_ramp && have_previous_ && !gap_allowed_ && ramp_step(previous_x_, a.x) != 1) {
        ++continuity_breaks;
      }
      previous_x_ = a.x;
      have_previous_ = true;
      gap_allowed_ = false;
      samples.push_back(a);
    }
  }

  RampSignal ramp_;
  std::array<RawAccel, Mpu9250Driver::kFullFifoSamples> buffer_{};
  bool have_previous_ = false;
  bool gap_allowed_ = true;
  std::int16_t previous_x_ = 0;
};

std::uint64_t anomalies(const DriverCounters& c) {
  return c[DriverCounter::bad_register] + c[DriverCounter::bad_transfer] +
         c[DriverCounter::fifo_overflow] + c[DriverCounter::resync] +
         c[DriverCounter::missed_deadline] + c[DriverCounter::full_reset] +
         c[DriverCounter::who_am_i_rejected] + c[DriverCounter::chip_missing];
}

class DriverTest : public ::testing::TestWithParam<Flavor> {
 protected:
  void TearDown() override {
    if (rig_) {
      // SPI: configuration never at the fast clock. I2C: the driver never disabled the I2C slave.
      EXPECT_EQ(rig_->chip->stats().clock_violations, 0u);
      EXPECT_FALSE(rig_->chip->i2c_locked_out());
      EXPECT_EQ(rig_->chip->stats().oversize_reads, 0u);
      EXPECT_EQ(rig_->chip->stats().bad_addresses, 0u);
    }
  }
  Rig& make(SimMpu9250Options options = {}, hil_sim::ChipSignal* signal = nullptr,
            Mpu9250Config config = {}) {
    rig_ = std::make_unique<Rig>(GetParam(), options, signal, config);
    return *rig_;
  }
  Rig& started(SimMpu9250Options options = {}) {
    Rig& rig = make(options);
    EXPECT_GT(rig.run_until_running(400), 0);
    rig.clear_record();
    return rig;
  }

  std::unique_ptr<Rig> rig_;
};

TEST_P(DriverTest, StartsWithinItsTimeLimitsAndTheTableReadsBack) {
  Rig& rig = make();
  const int ms = rig.run_until_running(400);
  // H_RESET, 100 ms settle, SIGNAL_PATH_RESET, 100 ms settle, configure.
  EXPECT_GE(ms, 200);
  EXPECT_LE(ms, 210);
  EXPECT_EQ(rig.fault_reads, ms) << "every call before FIFO_READ reports sensor_fault";
  for (const RegisterSetting& s : rig.driver->table().settings()) {
    EXPECT_TRUE(s.matches(rig.chip->peek(address(s.reg))))
        << "register 0x" << std::hex << int(address(s.reg)) << " = 0x"
        << int(rig.chip->peek(address(s.reg)));
  }
  EXPECT_EQ(rig.chip->peek(address(Register::ACCEL_CONFIG)), 0x18);   // ±16 g
  EXPECT_EQ(rig.chip->peek(address(Register::ACCEL_CONFIG2)), 0x08);  // ACCEL_FCHOICE_B
  EXPECT_EQ(rig.chip->peek(address(Register::CONFIG)), 0x47);         // FIFO_MODE, DLPF_CFG 7
  EXPECT_EQ(rig.chip->peek(address(Register::FIFO_EN)), 0x88);        // TEMP_OUT, ACCEL
  EXPECT_EQ(rig.chip->peek(address(Register::INT_ENABLE)), 0x00);
  const DriverCounters c = rig.driver->counters();
  EXPECT_EQ(anomalies(c), 0u);
  EXPECT_EQ(c[DriverCounter::fifo_reset], 1u);
  EXPECT_EQ(describe(rig.driver->status()), "MPU-9250 running (WHO_AM_I 0x71)");
}

TEST_P(DriverTest, DeliversEveryAccelerometerSampleOnceAtFourKilohertz) {
  Rig& rig = started();
  rig.run_ms(1000);
  // 4000 samples per second, ±1 for where the first and last pair fall.
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 4000.0, 1.0);
  EXPECT_EQ(rig.continuity_breaks, 0);
  EXPECT_EQ(rig.flagged_reads, 0);
  EXPECT_EQ(anomalies(rig.driver->counters()), 0u);
  for (const RawAccel& a : rig.samples) {
    ASSERT_EQ(a.y, -5000);
    ASSERT_EQ(a.temp_raw, 1335);  // (25 - 21) · 333.87
  }
  EXPECT_EQ(rig.driver->status().temperature_raw, 1335);
}

TEST_P(DriverTest, SampleCountFollowsTheChipsOwnClock) {
  Rig& rig = started({.clock_error = 0.007});
  rig.run_ms(1000);
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 4028.0, 1.0);
  EXPECT_EQ(rig.continuity_breaks, 0);
}

TEST_P(DriverTest, RefusesAnUnknownWhoAmIAndNamesTheValue) {
  Rig& rig = make({.who_am_i = 0x70});  // an MPU-6500 answers 0x70
  rig.run_ms(2500);
  EXPECT_FALSE(rig.running());
  EXPECT_TRUE(rig.samples.empty());
  EXPECT_EQ(rig.fault_reads, 2500);
  const DriverStatus s = rig.driver->status();
  EXPECT_EQ(s.fault, DriverFault::wrong_chip);
  EXPECT_EQ(s.who_am_i, 0x70);
  EXPECT_NE(describe(s).find("WHO_AM_I is 0x70"), std::string::npos) << describe(s);
  // One look per 1 s retry plus the first: 100 ms, 1.2 s, 2.3 s.
  EXPECT_EQ(s.counters[DriverCounter::who_am_i_rejected], 3u);

  rig.chip->set_who_am_i(0x71);  // the genuine part is fitted
  EXPECT_GT(rig.run_until_running(1500), 0);
}

TEST_P(DriverTest, AcceptsTheMpu9255) {
  Rig& rig = make({.who_am_i = 0x73});
  EXPECT_GT(rig.run_until_running(400), 0);
  rig.run_ms(10);
  EXPECT_FALSE(rig.samples.empty());
}

TEST_P(DriverTest, OverflowResetsTheFifoFlagsTheReadAndCounts) {
  Rig& rig = started();
  rig.run_ms(100);
  rig.step(20 * kMs);  // the acquisition thread stalled for 20 ms: the 8 ms FIFO overflowed
  EXPECT_EQ(rig.overflow_reads, 1);
  rig.run_ms(100);
  const DriverCounters c = rig.driver->counters();
  EXPECT_EQ(c[DriverCounter::fifo_overflow], 1u);
  EXPECT_EQ(c[DriverCounter::fifo_reset], 2u);
  EXPECT_EQ(rig.continuity_breaks, 0);
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 800.0, 2.0);
  EXPECT_TRUE(rig.running());
}

TEST_P(DriverTest, ForcedOverflowIsHandledLikeARealOne) {
  Rig& rig = started();
  rig.run_ms(50);
  rig.chip->force_fifo_overflow();
  rig.run_ms(50);
  EXPECT_EQ(rig.overflow_reads, 1);
  EXPECT_EQ(rig.counter(DriverCounter::fifo_overflow), 1u);
  EXPECT_EQ(rig.continuity_breaks, 0);
}

// Whether the pairing could catch a loss depends on which copy sits at the FIFO's head, so each
// loss is injected at both pair phases (one extra 125 µs record shifts the phase).
TEST_P(DriverTest, ShiftedRecordsAreCaughtByTheTemperatureSlot) {
  for (const std::int64_t phase_ns : {0, 125'000}) {
    Rig& rig = started();
    rig.step(kStepNs + phase_ns);
    rig.run_ms(50);
    rig.clock.advance_ms(1);
    rig.chip->drop_fifo_bytes(2);  // every record now starts at ACCEL_YOUT_H
    rig.step(0);
    rig.run_ms(50);
    EXPECT_EQ(rig.misaligned_reads, 1) << phase_ns;
    EXPECT_EQ(rig.counter(DriverCounter::resync), 1u) << phase_ns;
    EXPECT_EQ(rig.counter(DriverCounter::fifo_reset), 2u) << phase_ns;
    EXPECT_EQ(rig.continuity_breaks, 0) << phase_ns;
    for (const RawAccel& a : rig.samples) ASSERT_EQ(a.y, -5000) << "a shifted record delivered";
    EXPECT_TRUE(rig.running());
  }
}

TEST_P(DriverTest, ALostRecordIsCaughtByTheDuplicatePairing) {
  for (const std::int64_t phase_ns : {0, 125'000}) {
    Rig& rig = started();
    rig.step(kStepNs + phase_ns);
    rig.run_ms(50);
    rig.clock.advance_ms(1);
    rig.chip->drop_fifo_bytes(8);  // one whole record: framing intact, pairing off by one
    rig.step(0);
    rig.run_ms(50);
    EXPECT_EQ(rig.counter(DriverCounter::resync), 1u) << phase_ns;
    EXPECT_EQ(rig.misaligned_reads, 1) << phase_ns;
    EXPECT_EQ(rig.continuity_breaks, 0) << phase_ns;
  }
}

TEST_P(DriverTest, RunningRecheckRepairsACorruptedRegister) {
  Rig& rig = started();
  rig.run_ms(20);
  rig.chip->corrupt_register(address(Register::ACCEL_CONFIG), 0x00);  // ESD: back to ±2 g
  rig.check_ramp = false;  // samples taken at ±2 g before the check reaches the row are wrong
  int detected_ms = -1;
  for (int ms = 1; ms <= 30 && detected_ms < 0; ++ms) {
    rig.step();
    if (rig.counter(DriverCounter::bad_register) > 0) detected_ms = ms;
  }
  ASSERT_GT(detected_ms, 0);
  EXPECT_LE(detected_ms, 23) << "one row per 2 ms, 11 rows";
  EXPECT_EQ(rig.driver->status().fault, DriverFault::register_corrupted);
  EXPECT_EQ(rig.chip->peek(address(Register::ACCEL_CONFIG)), 0x18);
  EXPECT_GT(rig.run_until_running(20), 0);  // reconfigured without a chip reset
  EXPECT_EQ(rig.counter(DriverCounter::full_reset), 0u);
  rig.clear_record();
  rig.run_ms(100);
  EXPECT_EQ(rig.continuity_breaks, 0);
  EXPECT_EQ(rig.counter(DriverCounter::bad_register), 1u);
}

TEST_P(DriverTest, TransientBusErrorsAreCountedNotFatal) {
  Rig& rig = started();
  rig.run_ms(10);
  rig.chip->fail_next_transfers(2);
  rig.run_ms(100);
  EXPECT_EQ(rig.counter(DriverCounter::bad_transfer), 2u);
  EXPECT_EQ(rig.counter(DriverCounter::full_reset), 0u);
  EXPECT_EQ(rig.continuity_breaks, 0);
  EXPECT_TRUE(rig.running());
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 440.0, 2.0);
}

TEST_P(DriverTest, ContinuousBusFailuresForceAFullResetAndRecover) {
  Rig& rig = started();
  rig.run_ms(10);
  // ~20 fail while running (1 ms calls, 20 ms limit), the rest in the 100 ms reset retries.
  rig.chip->fail_next_transfers(26);
  bool saw_bus_failing = false;
  for (int ms = 0; ms < 100; ++ms) {
    rig.step();
    saw_bus_failing |= rig.driver->status().fault == DriverFault::bus_failing;
  }
  EXPECT_TRUE(saw_bus_failing);
  EXPECT_GE(rig.counter(DriverCounter::full_reset), 1u);
  EXPECT_GT(rig.run_until_running(1000), 0);
  rig.clear_record();
  rig.run_ms(100);
  EXPECT_EQ(rig.continuity_breaks, 0);
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 400.0, 2.0);
}

TEST_P(DriverTest, UnpluggedChipKeepsTheServiceServingAndRecoversByItself) {
  Rig& rig = started();
  rig.run_ms(100);
  rig.chip->unplug();
  rig.run_ms(150);  // detection: 20 ms of failures (or a bad re-check), then RESET
  rig.clear_record();
  rig.run_ms(1000);
  EXPECT_EQ(rig.fault_reads, 1000) << "every read while unplugged reports sensor_fault";
  EXPECT_TRUE(rig.samples.empty());
  const DriverStatus s = rig.driver->status();
  EXPECT_EQ(s.fault, DriverFault::no_chip);
  EXPECT_NE(describe(s).find("no MPU-9250 answering"), std::string::npos) << describe(s);
  EXPECT_GE(s.counters[DriverCounter::chip_missing], 8u);  // one look per ~100 ms
  EXPECT_GE(s.counters[DriverCounter::full_reset], 1u);

  rig.chip->replug();
  const int ms = rig.run_until_running(500);
  EXPECT_GT(ms, 0);
  EXPECT_LE(ms, 320);  // <= one 100 ms retry cycle + the 200 ms start
  rig.clear_record();
  rig.run_ms(100);
  EXPECT_EQ(rig.continuity_breaks, 0);
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 400.0, 2.0);
}

TEST_P(DriverTest, RandomBusErrorsNeverLoseDataSilently) {
  Rig& rig = started({.seed = 42});
  rig.chip->set_transfer_error_probability(0.01);
  rig.run_ms(2000);
  EXPECT_EQ(rig.continuity_breaks, 0);
  EXPECT_EQ(rig.counter(DriverCounter::resync), 0u) << "a failed burst resets the FIFO at once";
  EXPECT_GT(rig.counter(DriverCounter::bad_transfer), 20u);
  EXPECT_GT(rig.samples.size(), 7000u);
  rig.chip->set_transfer_error_probability(0.0);
  EXPECT_GT(rig.run_until_running(1000), 0);
}

TEST_P(DriverTest, SaturationIsFlaggedAndTemperatureCarried) {
  hil_sim::ConstantSignal hard_hit(
      {20.0 * hil_sim::kStandardGravity_m_s2, -20.0 * hil_sim::kStandardGravity_m_s2,
       hil_sim::kStandardGravity_m_s2},
      30.0);
  Rig& rig = make({}, &hard_hit);
  rig.check_ramp = false;
  ASSERT_GT(rig.run_until_running(400), 0);
  rig.clear_record();
  rig.run_ms(10);
  ASSERT_FALSE(rig.samples.empty());
  EXPECT_EQ(rig.saturated_reads, 10);
  EXPECT_EQ(rig.samples.front().x, 32767);
  EXPECT_EQ(rig.samples.front().y, -32768);
  EXPECT_EQ(rig.samples.front().z, 2048);
  EXPECT_EQ(rig.samples.front().temp_raw, 3005);  // (30 - 21) · 333.87 = 3004.8
  // A constant signal never locks the pairing phase, yet pairs are still taken: 4 kHz.
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 40.0, 1.0);
}

TEST_P(DriverTest, ASineArrivesWithinOneLsbOfItsQuantisedValue) {
  // 2 g at 15.37 Hz on x: the delivered extremes are the quantised peaks. Sampling at 4 kHz
  // misses a 15 Hz peak by at most A(1 - cos(π f / fs)) = 0.3 LSB; rounding adds 0.5 LSB.
  hil_sim::SineSignal sine({0.0, 0.0, 0.0}, {2.0 * hil_sim::kStandardGravity_m_s2, 0.0, 0.0},
                           15.37);
  Rig& rig = make({}, &sine);
  rig.check_ramp = false;
  ASSERT_GT(rig.run_until_running(400), 0);
  rig.clear_record();
  rig.run_ms(200);  // three periods
  std::int16_t lo = 0;
  std::int16_t hi = 0;
  for (const RawAccel& a : rig.samples) {
    lo = std::min(lo, a.x);
    hi = std::max(hi, a.x);
    ASSERT_EQ(a.y, 0);
  }
  EXPECT_NEAR(hi, 4096, 1);
  EXPECT_NEAR(lo, -4096, 1);
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 800.0, 1.0);
}

TEST_P(DriverTest, StuckSensorDataIsDeliveredAtTheAccelerometerRate) {
  Rig& rig = started();
  rig.run_ms(10);
  rig.chip->set_stuck(true);
  rig.check_ramp = false;
  rig.clear_record();
  rig.run_ms(100);
  ASSERT_GT(rig.samples.size(), 2u);
  for (std::size_t i = 2; i < rig.samples.size(); ++i) {
    ASSERT_EQ(rig.samples[i].x, rig.samples[1].x);
  }
  EXPECT_NEAR(static_cast<double>(rig.samples.size()), 400.0, 2.0);
  EXPECT_EQ(rig.counter(DriverCounter::resync), 0u);
}

TEST_P(DriverTest, DataReadyInterruptIsEnabledOnlyWhenAsked) {
  Rig& rig = make({}, nullptr, {.data_ready_interrupt = true});
  ASSERT_GT(rig.run_until_running(400), 0);
  EXPECT_EQ(rig.chip->peek(address(Register::INT_ENABLE)), mpu9250::INT_ENABLE_BIT::RAW_RDY_EN);
}

TEST_P(DriverTest, ShortOutputSpansAreFilledWithoutLoss) {
  Rig& rig = started();
  std::array<RawAccel, 3> small{};
  int total = 0;
  std::int16_t previous = 0;
  int breaks = 0;
  for (int i = 0; i < 200; ++i) {
    rig.clock.advance_ns(250'000);  // 4 kHz calls: one sample each on average
    const FifoRead r = rig.driver->service(small);
    ASSERT_LE(r.samples, small.size());
    ASSERT_FALSE(r.overflow || r.misaligned || r.sensor_fault);
    for (std::size_t k = 0; k < r.samples; ++k) {
      if (total > 0 && ramp_step(previous, small[k].x) != 1) ++breaks;
      previous = small[k].x;
      ++total;
    }
  }
  EXPECT_EQ(breaks, 0);
  EXPECT_NEAR(total, 200, 2);
}

INSTANTIATE_TEST_SUITE_P(BothBuses, DriverTest, ::testing::Values(kSpi, kI2c),
                         [](const ::testing::TestParamInfo<Flavor>& p) { return p.param.name; });

// --- flavour-specific behaviour ----------------------------------------------------------

TEST(DriverSpi, MissingChipIsFoundWhenMisoIdlesLow) {
  Rig rig(kSpi, {.spi_idle_byte = 0x00});
  ASSERT_GT(rig.run_until_running(400), 0);
  rig.chip->unplug();  // FIFO_COUNT now reads 0: only the register re-check can notice
  rig.run_ms(300);
  const DriverStatus s = rig.driver->status();
  EXPECT_EQ(s.fault, DriverFault::no_chip);
  EXPECT_EQ(s.who_am_i, 0x00);
  EXPECT_GE(s.counters[DriverCounter::bad_register], 1u);
  EXPECT_NE(describe(s).find("WHO_AM_I reads 0x00"), std::string::npos) << describe(s);
  rig.chip->replug();
  EXPECT_GT(rig.run_until_running(500), 0);
}

TEST(DriverSpi, SensorReadsUseTheFastClockAndConfigurationTheSlowOne) {
  Rig rig(kSpi);
  ASSERT_GT(rig.run_until_running(400), 0);
  rig.run_ms(200);
  EXPECT_EQ(rig.chip->stats().clock_violations, 0u);
  EXPECT_GT(rig.samples.size(), 700u);
}

TEST(DriverI2c, AnSpiConfiguredDriverLocksItselfOutOfAnI2cChip) {
  // Why BusKind matters: USER_CTRL.I2C_IF_DIS turns the I2C slave off until power-on.
  Rig rig(kI2c);
  Mpu9250Driver wrong(*rig.chip, rig.clock, {.bus = BusKind::spi, .max_read_bytes = 32});
  std::array<RawAccel, Mpu9250Driver::kFullFifoSamples> out{};
  for (int ms = 0; ms < 500; ++ms) {
    rig.clock.advance_ms(1);
    (void)wrong.service(out);
  }
  EXPECT_TRUE(rig.chip->i2c_locked_out());
  EXPECT_EQ(wrong.status().fault, DriverFault::no_chip);
  EXPECT_EQ(wrong.status().who_am_i_error, BusError::nack);
}

TEST(DriverI2c, FifoReadsAreSplitAtTheAdapterLimit) {
  Rig rig(kI2c);
  ASSERT_GT(rig.run_until_running(400), 0);
  rig.run_ms(7);
  rig.step(5 * kMs);  // 40 records = 320 bytes: ten 32-byte reads
  EXPECT_EQ(rig.chip->stats().oversize_reads, 0u);
  EXPECT_EQ(rig.counter(DriverCounter::bad_transfer), 0u);
  EXPECT_EQ(rig.counter(DriverCounter::missed_deadline), 0u);
  rig.step(7 * kMs);  // 56 records: more than 3/4 full
  EXPECT_EQ(rig.counter(DriverCounter::missed_deadline), 1u);
  EXPECT_EQ(rig.continuity_breaks, 0);
}

TEST(DriverCounters, EveryCounterHasAStableName) {
  std::vector<std::string> names;
  for (DriverCounter c : kAllDriverCounters) names.emplace_back(name(c));
  EXPECT_EQ(names, (std::vector<std::string>{"bad_register", "bad_transfer", "fifo_overflow",
                                             "fifo_reset", "resync", "missed_deadline",
                                             "full_reset", "who_am_i_rejected", "chip_missing"}));
}

TEST(DriverTable, RowsAreTheDatasheetSettings) {
  const RegisterTable t = configuration_table({});
  ASSERT_EQ(t.size, 11u);
  EXPECT_EQ(t.rows[0].reg, Register::PWR_MGMT_1);
  EXPECT_TRUE(t.rows[0].matches(0x01));
  EXPECT_FALSE(t.rows[0].matches(0x41)) << "SLEEP must be clear";
  EXPECT_FALSE(t.rows[0].matches(0x00)) << "CLKSEL must be 1 (PLL)";
  for (const RegisterSetting& s : t.settings()) {
    EXPECT_EQ(s.set_bits & s.clear_bits, 0) << "row 0x" << std::hex << int(address(s.reg));
    EXPECT_TRUE(s.matches(s.applied_to(0x00)));
    EXPECT_TRUE(s.matches(s.applied_to(0xFF)));
  }
}

}  // namespace
}  // namespace orbitmon::firmware
