#pragma once
// MPU-9250 registers with the datasheet's names (InvenSense RM-MPU-9250A-00 rev 1.4, "Register
// Map and Descriptions", 9/9/2013), PX4 style: one enum of addresses, bit constants per register.
// Only what the driver and the simulated chip (hil_sim) use. docs/driver.md cites the sections.

#include <cstddef>
#include <cstdint>

namespace orbitmon::firmware::mpu9250 {

inline constexpr std::uint8_t Bit0 = 1u << 0;
inline constexpr std::uint8_t Bit1 = 1u << 1;
inline constexpr std::uint8_t Bit2 = 1u << 2;
inline constexpr std::uint8_t Bit3 = 1u << 3;
inline constexpr std::uint8_t Bit4 = 1u << 4;
inline constexpr std::uint8_t Bit5 = 1u << 5;
inline constexpr std::uint8_t Bit6 = 1u << 6;
inline constexpr std::uint8_t Bit7 = 1u << 7;

inline constexpr std::uint8_t WHOAMI_MPU9250 = 0x71;
inline constexpr std::uint8_t WHOAMI_MPU9255 = 0x73;
// "The reset value is 0x00 for all registers other than PWR_MGMT_1 (0x01) and WHO_AM_I (0x71)."
inline constexpr std::uint8_t PWR_MGMT_1_RESET_VALUE = 0x01;

// SPI: bit 7 of the address byte selects a read. Configuration at <= 1 MHz; sensor and interrupt
// registers may be read at up to 20 MHz (product spec); PX4 also reads FIFO_COUNT/FIFO_R_W fast.
inline constexpr std::uint8_t SPI_READ_FLAG = 0x80;
inline constexpr std::uint32_t SPI_CONFIG_CLOCK_HZ = 1'000'000;
inline constexpr std::uint32_t SPI_SENSOR_CLOCK_HZ = 10'000'000;  // PX4's choice, half the max

inline constexpr double ACCEL_LSB_PER_G_16G = 2048.0;  // ACCEL_FS_SEL = 3
inline constexpr double TEMP_SENSITIVITY_LSB_PER_C = 333.87;
inline constexpr double TEMP_OFFSET_C = 21.0;  // TEMP_degC = TEMP_OUT / 333.87 + 21

enum class Register : std::uint8_t {
  SMPLRT_DIV = 0x19,
  CONFIG = 0x1A,
  GYRO_CONFIG = 0x1B,
  ACCEL_CONFIG = 0x1C,
  ACCEL_CONFIG2 = 0x1D,

  FIFO_EN = 0x23,
  I2C_MST_CTRL = 0x24,
  I2C_SLV4_DI = 0x35,
  I2C_MST_STATUS = 0x36,
  INT_PIN_CFG = 0x37,
  INT_ENABLE = 0x38,
  INT_STATUS = 0x3A,

  ACCEL_XOUT_H = 0x3B,
  ACCEL_XOUT_L = 0x3C,
  ACCEL_YOUT_H = 0x3D,
  ACCEL_YOUT_L = 0x3E,
  ACCEL_ZOUT_H = 0x3F,
  ACCEL_ZOUT_L = 0x40,
  TEMP_OUT_H = 0x41,
  TEMP_OUT_L = 0x42,
  GYRO_XOUT_H = 0x43,
  GYRO_ZOUT_L = 0x48,
  EXT_SENS_DATA_00 = 0x49,
  EXT_SENS_DATA_23 = 0x60,

  SIGNAL_PATH_RESET = 0x68,
  USER_CTRL = 0x6A,
  PWR_MGMT_1 = 0x6B,
  PWR_MGMT_2 = 0x6C,

  FIFO_COUNTH = 0x72,
  FIFO_COUNTL = 0x73,
  FIFO_R_W = 0x74,
  WHO_AM_I = 0x75,
};

[[nodiscard]] constexpr std::uint8_t address(Register r) noexcept {
  return static_cast<std::uint8_t>(r);
}

// Register 26 CONFIG
namespace CONFIG_BIT {
inline constexpr std::uint8_t FIFO_MODE = Bit6;  // 1: when full, new samples are not written
inline constexpr std::uint8_t EXT_SYNC_SET = Bit5 | Bit4 | Bit3;
inline constexpr std::uint8_t DLPF_CFG = Bit2 | Bit1 | Bit0;  // field mask
inline constexpr std::uint8_t DLPF_CFG_3600HZ_8KHZ = 7;       // gyro BW 3600 Hz, Fs 8 kHz
}  // namespace CONFIG_BIT

// Register 27 GYRO_CONFIG
namespace GYRO_CONFIG_BIT {
inline constexpr std::uint8_t GYRO_SELF_TEST = Bit7 | Bit6 | Bit5;  // XGYRO/YGYRO/ZGYRO_Cten
inline constexpr std::uint8_t GYRO_FS_SEL = Bit4 | Bit3;
inline constexpr std::uint8_t FCHOICE_B = Bit1 | Bit0;  // != 0: 32 kHz paths, DLPF_CFG ignored
}  // namespace GYRO_CONFIG_BIT

// Register 28 ACCEL_CONFIG
namespace ACCEL_CONFIG_BIT {
inline constexpr std::uint8_t ACCEL_SELF_TEST = Bit7 | Bit6 | Bit5;  // ax/ay/az_st_en
inline constexpr std::uint8_t ACCEL_FS_SEL = Bit4 | Bit3;            // field mask
inline constexpr std::uint8_t ACCEL_FS_SEL_2G = 0;
inline constexpr std::uint8_t ACCEL_FS_SEL_16G = Bit4 | Bit3;
}  // namespace ACCEL_CONFIG_BIT

// Register 29 ACCEL_CONFIG 2
namespace ACCEL_CONFIG2_BIT {
inline constexpr std::uint8_t ACCEL_FCHOICE_B = Bit3;  // 1: DLPF bypassed, 1.13 kHz BW, 4 kHz
inline constexpr std::uint8_t A_DLPF_CFG = Bit2 | Bit1 | Bit0;
}  // namespace ACCEL_CONFIG2_BIT

// Register 35 FIFO_EN: what is written to the FIFO at the sample rate, in register order.
namespace FIFO_EN_BIT {
inline constexpr std::uint8_t TEMP_OUT = Bit7;
inline constexpr std::uint8_t GYRO_XOUT = Bit6;
inline constexpr std::uint8_t GYRO_YOUT = Bit5;
inline constexpr std::uint8_t GYRO_ZOUT = Bit4;
inline constexpr std::uint8_t ACCEL = Bit3;
inline constexpr std::uint8_t SLV_2 = Bit2;
inline constexpr std::uint8_t SLV_1 = Bit1;
inline constexpr std::uint8_t SLV_0 = Bit0;
}  // namespace FIFO_EN_BIT

// Register 55 INT_PIN_CFG
namespace INT_PIN_CFG_BIT {
inline constexpr std::uint8_t ACTL = Bit7;
inline constexpr std::uint8_t LATCH_INT_EN = Bit5;
inline constexpr std::uint8_t INT_ANYRD_2CLEAR = Bit4;
}  // namespace INT_PIN_CFG_BIT

// Register 56 INT_ENABLE
namespace INT_ENABLE_BIT {
inline constexpr std::uint8_t WOM_EN = Bit6;
inline constexpr std::uint8_t FIFO_OFLOW_EN = Bit4;
inline constexpr std::uint8_t FSYNC_INT_EN = Bit3;
inline constexpr std::uint8_t RAW_RDY_EN = Bit0;
}  // namespace INT_ENABLE_BIT

// Register 58 INT_STATUS (cleared by reading it)
namespace INT_STATUS_BIT {
inline constexpr std::uint8_t WOM_INT = Bit6;
inline constexpr std::uint8_t FIFO_OFLOW_INT = Bit4;
inline constexpr std::uint8_t FSYNC_INT = Bit3;
inline constexpr std::uint8_t RAW_DATA_RDY_INT = Bit0;
}  // namespace INT_STATUS_BIT

// Register 104 SIGNAL_PATH_RESET
namespace SIGNAL_PATH_RESET_BIT {
inline constexpr std::uint8_t GYRO_RST = Bit2;
inline constexpr std::uint8_t ACCEL_RST = Bit1;
inline constexpr std::uint8_t TEMP_RST = Bit0;
}  // namespace SIGNAL_PATH_RESET_BIT

// Register 106 USER_CTRL
namespace USER_CTRL_BIT {
inline constexpr std::uint8_t FIFO_EN = Bit6;     // FIFO access from the serial interface
inline constexpr std::uint8_t I2C_MST_EN = Bit5;  // auxiliary I2C master (magnetometer)
inline constexpr std::uint8_t I2C_IF_DIS = Bit4;  // SPI only; auto clears
inline constexpr std::uint8_t FIFO_RST = Bit2;    // auto clears
inline constexpr std::uint8_t I2C_MST_RST = Bit1;
inline constexpr std::uint8_t SIG_COND_RST = Bit0;
}  // namespace USER_CTRL_BIT

// Register 107 PWR_MGMT_1
namespace PWR_MGMT_1_BIT {
inline constexpr std::uint8_t H_RESET = Bit7;  // auto clears
inline constexpr std::uint8_t SLEEP = Bit6;
inline constexpr std::uint8_t CYCLE = Bit5;
inline constexpr std::uint8_t GYRO_STANDBY = Bit4;
inline constexpr std::uint8_t PD_PTAT = Bit3;
inline constexpr std::uint8_t CLKSEL = Bit2 | Bit1 | Bit0;  // field mask
inline constexpr std::uint8_t CLKSEL_AUTO = 1;              // PLL if ready, else internal
inline constexpr std::uint8_t CLKSEL_STOP = 7;
}  // namespace PWR_MGMT_1_BIT

// Register 108 PWR_MGMT_2
namespace PWR_MGMT_2_BIT {
inline constexpr std::uint8_t DIS_XA = Bit5;
inline constexpr std::uint8_t DIS_YA = Bit4;
inline constexpr std::uint8_t DIS_ZA = Bit3;
inline constexpr std::uint8_t DIS_XG = Bit2;
inline constexpr std::uint8_t DIS_YG = Bit1;
inline constexpr std::uint8_t DIS_ZG = Bit0;
}  // namespace PWR_MGMT_2_BIT

namespace FIFO {
inline constexpr std::size_t SIZE = 512;                   // bytes
inline constexpr std::uint16_t COUNT_MASK = 0x1FFF;        // FIFO_CNT[12:0]
inline constexpr std::int64_t SAMPLE_PERIOD_NS = 125'000;  // 8 kHz with DLPF_CFG = 7
inline constexpr std::int64_t ACCEL_PERIOD_NS = 250'000;   // 4 kHz with ACCEL_FCHOICE_B = 1

// One record with FIFO_EN = TEMP_OUT | ACCEL (written in register order 59..66).
struct DATA {
  std::uint8_t ACCEL_XOUT_H;
  std::uint8_t ACCEL_XOUT_L;
  std::uint8_t ACCEL_YOUT_H;
  std::uint8_t ACCEL_YOUT_L;
  std::uint8_t ACCEL_ZOUT_H;
  std::uint8_t ACCEL_ZOUT_L;
  std::uint8_t TEMP_OUT_H;
  std::uint8_t TEMP_OUT_L;
};
static_assert(sizeof(DATA) == 8);
static_assert(SIZE % sizeof(DATA) == 0, "a full FIFO holds whole records");
}  // namespace FIFO

}  // namespace orbitmon::firmware::mpu9250
