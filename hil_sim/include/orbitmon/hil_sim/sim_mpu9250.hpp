#pragma once
// The MPU-9250 as a register file with chip semantics behind the RegisterBus interface (Zephyr
// emulator style), so the unmodified driver runs against it. What it models, after
// RM-MPU-9250A-00 rev 1.4 (docs/driver.md, "Simulated chip"):
//  - reset values (all 0x00 but PWR_MGMT_1 = 0x01, WHO_AM_I = 0x71), H_RESET with a busy time,
//    auto-clearing bits (H_RESET, FIFO_RST, I2C_IF_DIS, SIG_COND_RST), read-only registers;
//  - its own sample clock: chip time = (1 + clock_error) × true time since power-on; samples at
//    8 kHz (DLPF_CFG 0/7), 32 kHz (FCHOICE_B != 0) or 1 kHz / (1 + SMPLRT_DIV); accelerometer
//    values at 4 kHz (ACCEL_FCHOICE_B = 1) or 1 kHz, so at 8 kHz every value appears twice;
//  - the 512-byte FIFO filled lazily, up to "now", with the FIFO_EN sources in register order;
//    overflow per CONFIG.FIFO_MODE (1: new data dropped, 0: oldest dropped) with
//    INT_STATUS.FIFO_OFLOW_INT; FIFO_COUNTH latching; an empty FIFO returns the last byte read;
//  - quantisation at ACCEL_FS_SEL's sensitivity and int16 saturation; TEMP_OUT = (T-21)·333.87;
//  - bus flavours: SPI (no acknowledge: an absent chip reads as the idle MISO level; writes and
//    non-sensor reads at the fast clock are violations, counted, written nowhere / read as
//    garbage) and I2C (acknowledge: an absent chip NACKs; an adapter limit on read length;
//    I2C_IF_DIS locks the I2C interface out until power-on).
// Not thread safe: call the fault hooks from the thread driving the bus, between transfers.

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string_view>

#include "orbitmon/firmware/clock.hpp"
#include "orbitmon/firmware/register_bus.hpp"
#include "orbitmon/hil_sim/chip_signal.hpp"

namespace orbitmon::hil_sim {

enum class SimBusFlavor : std::uint8_t { spi, i2c };

struct SimMpu9250Options {
  SimBusFlavor flavor = SimBusFlavor::spi;
  double clock_error = 0.0;                // +0.007: the chip's clock runs 0.7 % fast
  std::uint8_t who_am_i = 0x71;            // 0x73 for an MPU-9255, anything else for a clone
  std::size_t i2c_max_read_bytes = 32;     // the adapter's message limit; longer reads fail (io)
  std::uint8_t spi_idle_byte = 0xFF;       // what MISO reads when nothing drives it
  std::int64_t reset_busy_ns = 1'000'000;  // after H_RESET / power-on, PWR_MGMT_1.H_RESET reads 1
  std::uint64_t seed = 1;                  // random transfer errors
};

struct SimMpu9250Stats {
  std::uint64_t transfers = 0;         // read/write calls
  std::uint64_t failed_transfers = 0;  // returned an error
  std::uint64_t clock_violations = 0;  // SPI: write or non-sensor read at the fast clock
  std::uint64_t bad_addresses = 0;     // register address > 0x7F (the read flag is the bus's job)
  std::uint64_t oversize_reads = 0;    // I2C: longer than the adapter limit
  std::uint64_t fifo_overflows = 0;    // sample writes that did not fit
  std::uint64_t fifo_records = 0;      // sample writes into the FIFO
  std::uint64_t power_ons = 0;
};

class SimMpu9250 final : public firmware::RegisterBus {
 public:
  static constexpr std::size_t kFifoBytes = 512;

  SimMpu9250(const firmware::Clock& clock, ChipSignal& signal, SimMpu9250Options options = {});

  firmware::BusError read(std::uint8_t reg, std::uint8_t* data, std::size_t n) noexcept override;
  firmware::BusError write(std::uint8_t reg, std::uint8_t value) noexcept override;
  void set_fast_clock(bool fast) noexcept override { fast_clock_ = fast; }
  [[nodiscard]] std::string_view name() const noexcept override;

  // Fault injection. An injected failure of a FIFO_R_W burst pops half the bytes first (the
  // transfer broke off midway), so framing is lost unless the driver resets the FIFO.
  void fail_next_transfers(std::size_t count, firmware::BusError error = firmware::BusError::io);
  void set_transfer_error_probability(double p, firmware::BusError error = firmware::BusError::io);
  void unplug();               // every transfer: SPI reads the idle byte, I2C NACKs
  void replug();               // power-on: registers reset, FIFO empty, clock restarts
  void set_stuck(bool stuck);  // sensor registers (and so the FIFO) repeat the last sample
  void force_fifo_overflow();  // fill the FIFO with the current sample until one write overflows
  void corrupt_register(std::uint8_t reg, std::uint8_t value);  // behind the driver's back
  void set_who_am_i(std::uint8_t value);
  void drop_fifo_bytes(std::size_t count);  // lose bytes at the FIFO's head: framing shifts

  // Observation (no side effects, no time advance).
  [[nodiscard]] std::uint8_t peek(std::uint8_t reg) const noexcept { return regs_[reg & 0x7F]; }
  [[nodiscard]] std::size_t fifo_level() const noexcept { return fifo_size_; }
  [[nodiscard]] const SimMpu9250Stats& stats() const noexcept { return stats_; }
  [[nodiscard]] bool present() const noexcept { return present_; }
  [[nodiscard]] bool i2c_locked_out() const noexcept { return i2c_disabled_; }
  [[nodiscard]] const SimMpu9250Options& options() const noexcept { return options_; }
  // Brings the chip's state up to the clock's now (what any transfer does first).
  void advance() noexcept;

 private:
  void power_on() noexcept;
  void load_reset_values() noexcept;
  void retime() noexcept;
  void run_sample(std::int64_t tick) noexcept;
  void update_sensor_registers(std::int64_t chip_time_ns) noexcept;
  void push_record() noexcept;
  void push_byte(std::uint8_t b) noexcept;
  std::uint8_t pop_byte() noexcept;
  void clear_fifo() noexcept;

  std::uint8_t read_byte(std::uint8_t addr) noexcept;
  void write_byte(std::uint8_t addr, std::uint8_t value) noexcept;
  // Failure checks common to reads and writes; none() if the transfer may proceed.
  firmware::BusError injected_failure() noexcept;
  // Every transfer: count it, bring the chip up to now; false (counted) for an address > 0x7F.
  bool start_transfer(std::uint8_t reg_addr) noexcept;
  firmware::BusError failed(firmware::BusError e) noexcept;  // counts a failed transfer
  [[nodiscard]] bool fast_readable(std::uint8_t reg, std::size_t n) const noexcept;

  [[nodiscard]] std::int64_t chip_time_ns(std::int64_t true_ns) const noexcept;
  [[nodiscard]] double true_time_s(std::int64_t chip_ns) const noexcept;
  [[nodiscard]] bool sampling() const noexcept;
  [[nodiscard]] bool fifo_writing() const noexcept;
  [[nodiscard]] std::size_t record_bytes() const noexcept;

  const firmware::Clock& clock_;
  ChipSignal& signal_;
  SimMpu9250Options options_;
  SimMpu9250Stats stats_;

  std::array<std::uint8_t, 128> regs_{};
  bool present_ = true;
  bool fast_clock_ = false;
  bool i2c_disabled_ = false;
  bool stuck_ = false;
  std::int64_t power_on_ns_ = 0;    // true time of the last power-on
  std::int64_t busy_until_ns_ = 0;  // true time: H_RESET still in progress before this

  // Sample clock, in chip time.
  std::int64_t sample_period_ns_ = 125'000;
  std::int64_t accel_period_ns_ = 1'000'000;
  std::int64_t next_tick_ = 1;  // next sample index to run (sample k at k · sample_period)
  std::int64_t last_accel_index_ = -1;

  // FIFO ring buffer.
  std::array<std::uint8_t, kFifoBytes> fifo_{};
  std::size_t fifo_head_ = 0;
  std::size_t fifo_size_ = 0;
  std::uint8_t last_fifo_byte_ = 0;
  std::uint16_t latched_count_ = 0;

  // Injected transfer failures.
  std::size_t fail_next_ = 0;
  firmware::BusError fail_next_error_ = firmware::BusError::io;
  double error_probability_ = 0.0;
  firmware::BusError random_error_ = firmware::BusError::io;
  std::mt19937_64 rng_;
};

}  // namespace orbitmon::hil_sim
