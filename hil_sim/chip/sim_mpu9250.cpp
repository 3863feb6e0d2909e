#include "orbitmon/hil_sim/sim_mpu9250.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mpu9250_registers.hpp"

namespace orbitmon::hil_sim {

namespace {

using firmware::BusError;
namespace reg = firmware::mpu9250;
using reg::address;
using reg::Register;

constexpr std::uint8_t kAccelFirst = address(Register::ACCEL_XOUT_H);
constexpr std::uint8_t kSensorLast = address(Register::EXT_SENS_DATA_23);
constexpr std::uint8_t kFifoSources = reg::FIFO_EN_BIT::TEMP_OUT | reg::FIFO_EN_BIT::GYRO_XOUT |
                                      reg::FIFO_EN_BIT::GYRO_YOUT | reg::FIFO_EN_BIT::GYRO_ZOUT |
                                      reg::FIFO_EN_BIT::ACCEL;
// Sample indices a long-unread chip still has to generate: more than any FIFO content needs.
constexpr std::int64_t kCatchUpSamples = 2 * static_cast<std::int64_t>(SimMpu9250::kFifoBytes);

std::int16_t saturate(double counts) noexcept {
  if (std::isnan(counts)) return 0;
  constexpr double lo = std::numeric_limits<std::int16_t>::min();
  constexpr double hi = std::numeric_limits<std::int16_t>::max();
  return static_cast<std::int16_t>(std::lround(std::clamp(counts, lo, hi)));
}

bool read_only(std::uint8_t a) noexcept {
  return a == address(Register::INT_STATUS) || (a >= kAccelFirst && a <= kSensorLast) ||
         a == address(Register::I2C_SLV4_DI) || a == address(Register::I2C_MST_STATUS) ||
         a == address(Register::FIFO_COUNTH) || a == address(Register::FIFO_COUNTL) ||
         a == address(Register::WHO_AM_I);
}

}  // namespace

SimMpu9250::SimMpu9250(const firmware::Clock& clock, ChipSignal& signal, SimMpu9250Options options)
    : clock_(clock), signal_(signal), options_(options), rng_(options.seed) {
  power_on();
}

std::string_view SimMpu9250::name() const noexcept {
  return options_.flavor == SimBusFlavor::spi ? "sim-mpu9250/spi" : "sim-mpu9250/i2c";
}

// --- bus ---------------------------------------------------------------------------------

bool SimMpu9250::start_transfer(std::uint8_t reg_addr) noexcept {
  ++stats_.transfers;
  advance();
  if (reg_addr <= 0x7F) return true;
  ++stats_.bad_addresses;  // the read flag (bit 7) is the bus adapter's job, not the caller's
  return false;
}

BusError SimMpu9250::failed(BusError e) noexcept {
  ++stats_.failed_transfers;
  return e;
}

BusError SimMpu9250::read(std::uint8_t reg_addr, std::uint8_t* data, std::size_t n) noexcept {
  if (!start_transfer(reg_addr)) return failed(BusError::io);
  if (const BusError e = injected_failure(); e != BusError::none) {
    // A FIFO burst cut off midway has already popped what was clocked out.
    if (reg_addr == address(Register::FIFO_R_W) && present_) {
      for (std::size_t i = 0; i < n / 2; ++i) (void)read_byte(reg_addr);
    }
    return failed(e);
  }
  const bool spi = options_.flavor == SimBusFlavor::spi;
  if (!spi && (!present_ || i2c_disabled_)) return failed(BusError::nack);
  if (!spi && n > options_.i2c_max_read_bytes) {
    ++stats_.oversize_reads;
    return failed(BusError::io);
  }
  if (spi && (!present_ || (fast_clock_ && !fast_readable(reg_addr, n)))) {
    if (present_) ++stats_.clock_violations;
    std::fill_n(data, n, options_.spi_idle_byte);
    return BusError::none;  // SPI has no acknowledge: the master cannot tell
  }
  const bool fifo = reg_addr == address(Register::FIFO_R_W);
  for (std::size_t i = 0; i < n; ++i) {
    data[i] = read_byte(fifo ? reg_addr : static_cast<std::uint8_t>((reg_addr + i) & 0x7F));
  }
  if (regs_[address(Register::INT_PIN_CFG)] & reg::INT_PIN_CFG_BIT::INT_ANYRD_2CLEAR) {
    regs_[address(Register::INT_STATUS)] = 0;
  }
  return BusError::none;
}

BusError SimMpu9250::write(std::uint8_t reg_addr, std::uint8_t value) noexcept {
  if (!start_transfer(reg_addr)) return failed(BusError::io);
  if (const BusError e = injected_failure(); e != BusError::none) return failed(e);
  const bool spi = options_.flavor == SimBusFlavor::spi;
  if (!spi && (!present_ || i2c_disabled_)) return failed(BusError::nack);
  if (spi && !present_) return BusError::none;
  if (spi && fast_clock_) {  // writes are only specified up to 1 MHz: the chip may take garbage
    ++stats_.clock_violations;
    return BusError::none;
  }
  write_byte(reg_addr, value);
  return BusError::none;
}

BusError SimMpu9250::injected_failure() noexcept {
  if (fail_next_ > 0) {
    --fail_next_;
    return fail_next_error_;
  }
  if (error_probability_ > 0.0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < error_probability_) {
    return random_error_;
  }
  return BusError::none;
}

// Sensor and interrupt registers may be read at 20 MHz (product specification); PX4 reads
// FIFO_COUNT and FIFO_R_W at the fast clock too.
bool SimMpu9250::fast_readable(std::uint8_t r, std::size_t n) const noexcept {
  if (r == address(Register::FIFO_R_W)) return true;
  const std::size_t last = r + (n == 0 ? 0 : n - 1);
  const auto within = [&](Register lo, Register hi) {
    return r >= address(lo) && last <= address(hi);
  };
  return within(Register::INT_STATUS, Register::EXT_SENS_DATA_23) ||
         within(Register::FIFO_COUNTH, Register::FIFO_R_W);
}

std::uint8_t SimMpu9250::read_byte(std::uint8_t a) noexcept {
  switch (static_cast<Register>(a)) {
    case Register::INT_STATUS: {
      const std::uint8_t v = regs_[a];
      regs_[a] = 0;  // INT_ANYRD_2CLEAR = 0: cleared by reading INT_STATUS
      return v;
    }
    case Register::FIFO_COUNTH:  // reading the high byte latches both
      latched_count_ = static_cast<std::uint16_t>(fifo_size_);
      return static_cast<std::uint8_t>((latched_count_ >> 8) & 0x1F);
    case Register::FIFO_COUNTL:
      return static_cast<std::uint8_t>(latched_count_ & 0xFF);
    case Register::FIFO_R_W:
      // USER_CTRL.FIFO_EN = 0 disables FIFO access from the serial interface.
      if ((regs_[address(Register::USER_CTRL)] & reg::USER_CTRL_BIT::FIFO_EN) == 0) return 0;
      return pop_byte();
    case Register::WHO_AM_I:
      return options_.who_am_i;
    case Register::PWR_MGMT_1: {
      const bool busy = clock_.now_ns() < busy_until_ns_;
      return static_cast<std::uint8_t>(regs_[a] | (busy ? reg::PWR_MGMT_1_BIT::H_RESET : 0));
    }
    default:
      return regs_[a];
  }
}

void SimMpu9250::write_byte(std::uint8_t a, std::uint8_t v) noexcept {
  if (clock_.now_ns() < busy_until_ns_) return;  // still in reset: writes are lost
  if (read_only(a)) return;
  using namespace reg;
  switch (static_cast<Register>(a)) {
    case Register::PWR_MGMT_1:
      if (v & PWR_MGMT_1_BIT::H_RESET) {
        load_reset_values();
        clear_fifo();
        busy_until_ns_ = clock_.now_ns() + options_.reset_busy_ns;
      } else {
        regs_[a] = v;
      }
      retime();
      return;
    case Register::USER_CTRL:
      if (v & USER_CTRL_BIT::FIFO_RST) clear_fifo();
      if (v & USER_CTRL_BIT::SIG_COND_RST) {
        std::fill(regs_.begin() + kAccelFirst, regs_.begin() + address(Register::GYRO_ZOUT_L) + 1,
                  std::uint8_t{0});
        last_accel_index_ = -1;
      }
      if ((v & USER_CTRL_BIT::I2C_IF_DIS) && options_.flavor == SimBusFlavor::i2c) {
        i2c_disabled_ = true;  // the I2C slave is off until power-on: the master is locked out
      }
      regs_[a] = static_cast<std::uint8_t>(
          v & ~(USER_CTRL_BIT::I2C_IF_DIS | USER_CTRL_BIT::FIFO_RST | USER_CTRL_BIT::I2C_MST_RST |
                USER_CTRL_BIT::SIG_COND_RST));
      return;
    case Register::SIGNAL_PATH_RESET:  // reset pulses; sensor registers are not cleared
      regs_[a] = 0;
      return;
    case Register::FIFO_R_W:
      if (regs_[address(Register::USER_CTRL)] & USER_CTRL_BIT::FIFO_EN) push_byte(v);
      return;
    default:
      regs_[a] = v;
      retime();
      return;
  }
}

// --- time and samples --------------------------------------------------------------------

std::int64_t SimMpu9250::chip_time_ns(std::int64_t true_ns) const noexcept {
  const double elapsed = static_cast<double>(std::max<std::int64_t>(true_ns - power_on_ns_, 0));
  return static_cast<std::int64_t>(elapsed * (1.0 + options_.clock_error));
}

double SimMpu9250::true_time_s(std::int64_t chip_ns) const noexcept {
  return (static_cast<double>(power_on_ns_) +
          static_cast<double>(chip_ns) / (1.0 + options_.clock_error)) *
         1e-9;
}

void SimMpu9250::power_on() noexcept {
  ++stats_.power_ons;
  power_on_ns_ = clock_.now_ns();
  busy_until_ns_ = power_on_ns_ + options_.reset_busy_ns;
  i2c_disabled_ = false;
  load_reset_values();
  clear_fifo();
  sample_period_ns_ = 0;  // force retime() to restart the sample clock
  retime();
}

// RM-MPU-9250A-00 §3: 0x00 everywhere but PWR_MGMT_1 = 0x01 (WHO_AM_I comes from options_).
void SimMpu9250::load_reset_values() noexcept {
  regs_.fill(0);
  regs_[address(Register::PWR_MGMT_1)] = reg::PWR_MGMT_1_RESET_VALUE;
  latched_count_ = 0;
  last_accel_index_ = -1;
}

// The sample rate from CONFIG/GYRO_CONFIG/SMPLRT_DIV (§4.4-4.6) and the accelerometer output
// rate from ACCEL_CONFIG2 (§4.8). The sample clock keeps its phase unless its period changes.
void SimMpu9250::retime() noexcept {
  using namespace reg;
  const std::uint8_t fchoice_b = regs_[address(Register::GYRO_CONFIG)] & GYRO_CONFIG_BIT::FCHOICE_B;
  const std::uint8_t dlpf = regs_[address(Register::CONFIG)] & CONFIG_BIT::DLPF_CFG;
  std::int64_t period = 0;
  if (fchoice_b != 0) {
    period = 31'250;  // 32 kHz
  } else if (dlpf == 0 || dlpf == 7) {
    period = FIFO::SAMPLE_PERIOD_NS;  // 8 kHz
  } else {
    period = 1'000'000 * (1 + static_cast<std::int64_t>(regs_[address(Register::SMPLRT_DIV)]));
  }
  const bool accel_4k =
      regs_[address(Register::ACCEL_CONFIG2)] & ACCEL_CONFIG2_BIT::ACCEL_FCHOICE_B;
  const std::int64_t accel_period = accel_4k ? FIFO::ACCEL_PERIOD_NS : 1'000'000;
  if (accel_period != accel_period_ns_) {
    accel_period_ns_ = accel_period;
    last_accel_index_ = -1;
  }
  if (period != sample_period_ns_) {
    sample_period_ns_ = period;
    next_tick_ = chip_time_ns(clock_.now_ns()) / period + 1;
  }
}

bool SimMpu9250::sampling() const noexcept {
  const std::uint8_t power = regs_[address(Register::PWR_MGMT_1)];
  return (power & reg::PWR_MGMT_1_BIT::SLEEP) == 0 &&
         (power & reg::PWR_MGMT_1_BIT::CLKSEL) != reg::PWR_MGMT_1_BIT::CLKSEL_STOP;
}

bool SimMpu9250::fifo_writing() const noexcept {
  return sampling() && (regs_[address(Register::USER_CTRL)] & reg::USER_CTRL_BIT::FIFO_EN) &&
         (regs_[address(Register::FIFO_EN)] & kFifoSources);
}

std::size_t SimMpu9250::record_bytes() const noexcept {
  using namespace reg::FIFO_EN_BIT;
  const std::uint8_t en = regs_[address(Register::FIFO_EN)];
  return ((en & ACCEL) ? 6u : 0u) + ((en & TEMP_OUT) ? 2u : 0u) + ((en & GYRO_XOUT) ? 2u : 0u) +
         ((en & GYRO_YOUT) ? 2u : 0u) + ((en & GYRO_ZOUT) ? 2u : 0u);
}

// Runs every sample the chip took since the last transfer. A chip left unread for long only
// needs its last kCatchUpSamples (FIFO_MODE 0 keeps the newest data) or, with FIFO_MODE 1, the
// oldest ones that filled the FIFO before it stopped taking more.
void SimMpu9250::advance() noexcept {
  if (!present_) return;
  const std::int64_t last = chip_time_ns(clock_.now_ns()) / sample_period_ns_;
  if (last - next_tick_ > kCatchUpSamples) {
    const bool stop_when_full = regs_[address(Register::CONFIG)] & reg::CONFIG_BIT::FIFO_MODE;
    if (stop_when_full && fifo_writing()) {
      while (fifo_size_ + record_bytes() <= kFifoBytes && next_tick_ <= last) {
        run_sample(next_tick_++);
      }
    }
    const std::int64_t resume = last - kCatchUpSamples;
    if (resume > next_tick_ && fifo_writing()) {
      stats_.fifo_overflows += static_cast<std::uint64_t>(resume - next_tick_);
      regs_[address(Register::INT_STATUS)] |= reg::INT_STATUS_BIT::FIFO_OFLOW_INT;
    }
    next_tick_ = std::max(next_tick_, resume);
  }
  for (; next_tick_ <= last; ++next_tick_) run_sample(next_tick_);
}

void SimMpu9250::run_sample(std::int64_t tick) noexcept {
  const std::int64_t chip_t = tick * sample_period_ns_;
  const auto true_ns = static_cast<std::int64_t>(true_time_s(chip_t) * 1e9);
  if (true_ns < busy_until_ns_ || !sampling()) return;
  update_sensor_registers(chip_t);
  regs_[address(Register::INT_STATUS)] |= reg::INT_STATUS_BIT::RAW_DATA_RDY_INT;
  if (fifo_writing()) push_record();
}

void SimMpu9250::update_sensor_registers(std::int64_t chip_t) noexcept {
  if (stuck_) return;
  using namespace reg;
  const auto store = [this](Register high, std::int16_t v) {
    const auto u = static_cast<std::uint16_t>(v);
    regs_[address(high)] = static_cast<std::uint8_t>(u >> 8);
    regs_[address(high) + 1] = static_cast<std::uint8_t>(u & 0xFF);
  };
  const std::int64_t accel_index = chip_t / accel_period_ns_;
  if (accel_index != last_accel_index_) {
    last_accel_index_ = accel_index;
    const Eigen::Vector3d a =
        signal_.acceleration_m_s2(true_time_s(accel_index * accel_period_ns_));
    const int fs_sel =
        (regs_[address(Register::ACCEL_CONFIG)] & ACCEL_CONFIG_BIT::ACCEL_FS_SEL) >> 3;
    const double lsb_per_m_s2 = 16384.0 / static_cast<double>(1 << fs_sel) / kStandardGravity_m_s2;
    const std::uint8_t power2 = regs_[address(Register::PWR_MGMT_2)];
    const auto axis = [&](int i, std::uint8_t disabled) -> std::int16_t {
      return (power2 & disabled) ? std::int16_t{0} : saturate(a[i] * lsb_per_m_s2);
    };
    store(Register::ACCEL_XOUT_H, axis(0, PWR_MGMT_2_BIT::DIS_XA));
    store(Register::ACCEL_YOUT_H, axis(1, PWR_MGMT_2_BIT::DIS_YA));
    store(Register::ACCEL_ZOUT_H, axis(2, PWR_MGMT_2_BIT::DIS_ZA));
  }
  const double t_c = signal_.temperature_c(true_time_s(chip_t));
  store(Register::TEMP_OUT_H, saturate((t_c - TEMP_OFFSET_C) * TEMP_SENSITIVITY_LSB_PER_C));
}

// The enabled sensor registers, in register order (§4.37). With FIFO_MODE = 1 the bytes that do
// not fit are not written; with FIFO_MODE = 0 the oldest bytes make room.
void SimMpu9250::push_record() noexcept {
  using namespace reg::FIFO_EN_BIT;
  const std::uint8_t en = regs_[address(Register::FIFO_EN)];
  const std::size_t bytes = record_bytes();
  if (fifo_size_ + bytes > kFifoBytes) {
    ++stats_.fifo_overflows;
    regs_[address(Register::INT_STATUS)] |= reg::INT_STATUS_BIT::FIFO_OFLOW_INT;
  }
  ++stats_.fifo_records;
  const auto push_range = [this](Register first, int count) {
    for (int i = 0; i < count; ++i) push_byte(regs_[address(first) + i]);
  };
  if (en & ACCEL) push_range(Register::ACCEL_XOUT_H, 6);
  if (en & TEMP_OUT) push_range(Register::TEMP_OUT_H, 2);
  if (en & GYRO_XOUT) push_range(Register::GYRO_XOUT_H, 2);
  if (en & GYRO_YOUT) push_range(static_cast<Register>(address(Register::GYRO_XOUT_H) + 2), 2);
  if (en & GYRO_ZOUT) push_range(static_cast<Register>(address(Register::GYRO_XOUT_H) + 4), 2);
}

void SimMpu9250::push_byte(std::uint8_t b) noexcept {
  if (fifo_size_ < kFifoBytes) {
    fifo_[(fifo_head_ + fifo_size_) % kFifoBytes] = b;
    ++fifo_size_;
  } else if ((regs_[address(Register::CONFIG)] & reg::CONFIG_BIT::FIFO_MODE) == 0) {
    fifo_[fifo_head_] = b;  // the slot of the oldest byte, which becomes the newest
    fifo_head_ = (fifo_head_ + 1) % kFifoBytes;
  }
}

std::uint8_t SimMpu9250::pop_byte() noexcept {
  if (fifo_size_ == 0) return last_fifo_byte_;  // "returns the last byte previously read"
  last_fifo_byte_ = fifo_[fifo_head_];
  fifo_head_ = (fifo_head_ + 1) % kFifoBytes;
  --fifo_size_;
  return last_fifo_byte_;
}

void SimMpu9250::clear_fifo() noexcept {
  fifo_head_ = 0;
  fifo_size_ = 0;
}

// --- fault injection ---------------------------------------------------------------------

void SimMpu9250::fail_next_transfers(std::size_t count, BusError error) {
  fail_next_ = count;
  fail_next_error_ = error;
}

void SimMpu9250::set_transfer_error_probability(double p, BusError error) {
  error_probability_ = std::clamp(p, 0.0, 1.0);
  random_error_ = error;
}

void SimMpu9250::unplug() {
  advance();
  present_ = false;
}

void SimMpu9250::replug() {
  present_ = true;
  power_on();
}

void SimMpu9250::set_stuck(bool stuck) {
  advance();
  stuck_ = stuck;
}

void SimMpu9250::force_fifo_overflow() {
  advance();
  if (!fifo_writing()) return;
  const std::uint64_t before = stats_.fifo_overflows;
  for (std::size_t i = 0; i <= kFifoBytes && stats_.fifo_overflows == before; ++i) {
    push_record();
  }
}

void SimMpu9250::corrupt_register(std::uint8_t r, std::uint8_t value) {
  advance();
  regs_[r & 0x7F] = value;
  retime();
}

void SimMpu9250::set_who_am_i(std::uint8_t value) {
  options_.who_am_i = value;
}

void SimMpu9250::drop_fifo_bytes(std::size_t count) {
  advance();
  for (std::size_t i = 0; i < count && fifo_size_ > 0; ++i) (void)pop_byte();
}

}  // namespace orbitmon::hil_sim
