// The deployed backends: MPU-9250 over spidev or i2c-dev, CLOCK_MONOTONIC, and optionally the
// data-ready GPIO as an independent check of the chip's sample rate.
#include <stdexcept>

#include "data_ready_gpio.hpp"
#include "i2c_bus.hpp"
#include "service/sensor_backend.hpp"
#include "spidev_bus.hpp"

namespace orbitmon::firmware {

namespace {

class LinuxSensorBackend final : public SensorBackend {
 public:
  explicit LinuxSensorBackend(const ServiceConfig& c) {
    Mpu9250Config driver_config;
    driver_config.data_ready_interrupt = c.data_ready.enabled;
    if (c.backend == SensorBackendKind::spi) {
      bus_ = std::make_unique<SpidevBus>(c.spi);
      driver_config.bus = BusKind::spi;
      description_ = "MPU-9250 on SPI " + c.spi.path;
    } else {
      bus_ = std::make_unique<I2cBus>(c.i2c);
      driver_config.bus = BusKind::i2c;
      driver_config.max_read_bytes = c.i2c.max_read_bytes;
      description_ = "MPU-9250 on I2C " + c.i2c.path + " address " + std::to_string(c.i2c.address);
    }
    if (c.data_ready.enabled) {
      data_ready_ = std::make_unique<DataReadyGpio>(c.data_ready.gpio);
      description_ += ", data-ready on " + c.data_ready.gpio.chip + " line " +
                      std::to_string(c.data_ready.gpio.line_offset);
    }
    driver_ = std::make_unique<Mpu9250Driver>(*bus_, clock_, driver_config);
    origin_ns_ = clock_.now_ns();
  }

  Clock& clock() noexcept override { return clock_; }
  AccelSource& source() noexcept override { return *driver_; }
  DriverStatus driver_status() const noexcept override { return driver_->status(); }
  std::string description() const override { return description_; }
  std::int64_t origin_ns() const noexcept override { return origin_ns_; }

  void poll() noexcept override {
    if (data_ready_) data_ready_->poll();
  }
  std::string extra_status() const override {
    if (!data_ready_) return {};
    return "data-ready edges " + std::to_string(data_ready_->edges_seen()) + ", edge rate " +
           std::to_string(data_ready_->edge_rate_hz()) + " Hz";
  }

 private:
  MonotonicClock clock_;
  std::unique_ptr<RegisterBus> bus_;
  std::unique_ptr<DataReadyGpio> data_ready_;
  std::unique_ptr<Mpu9250Driver> driver_;
  std::string description_;
  std::int64_t origin_ns_ = 0;
};

}  // namespace

std::unique_ptr<SensorBackend> make_linux_backend(const ServiceConfig& config) {
  if (config.backend == SensorBackendKind::sim) {
    throw std::logic_error("make_linux_backend: backend \"sim\" is built by orbitmond's main");
  }
  return std::make_unique<LinuxSensorBackend>(config);
}

}  // namespace orbitmon::firmware
