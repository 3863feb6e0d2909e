#include "sim_backend.hpp"

#include <algorithm>
#include <mutex>
#include <sstream>

#include "mpu9250_driver.hpp"
#include "orbitmon/hil_sim/chip_signal.hpp"
#include "orbitmon/hil_sim/scenario_player.hpp"
#include "orbitmon/hil_sim/sim_mpu9250.hpp"
#include "orbitmon/hil_sim/virtual_clock.hpp"
#include "paced_clock.hpp"
#include "scenario_fault_bus.hpp"

namespace orbitmon::orbitmond {

namespace {

using firmware::Clock;
using hil_sim::VirtualClock;

constexpr std::int64_t kSecond = 1'000'000'000;

// The chip asks for the signal on the Clock's time line; the scenario counts from its origin.
class ScenarioSignal final : public hil_sim::ChipSignal {
 public:
  ScenarioSignal(hil_sim::ScenarioPlayer& player, std::int64_t origin_ns)
      : player_(player), origin_s_(1e-9 * static_cast<double>(origin_ns)) {}
  Eigen::Vector3d acceleration_m_s2(double t_s) override {
    return player_.acceleration_m_s2(t_s - origin_s_);
  }
  double temperature_c(double t_s) override { return player_.temperature_c(t_s - origin_s_); }

 private:
  hil_sim::ScenarioPlayer& player_;
  double origin_s_;
};

class SimSensorBackend final : public firmware::SensorBackend {
 public:
  SimSensorBackend(const firmware::ServiceConfig& c, hil_sim::Scenario scenario,
                   const SimTiming& timing)
      : virtual_(timing.virtual_time ? std::make_unique<VirtualClock>(0) : nullptr),
        paced_(timing.virtual_time && timing.speed > 0.0
                   ? std::make_unique<PacedClock>(*virtual_, timing.speed)
                   : nullptr),
        monotonic_(timing.virtual_time ? nullptr : std::make_unique<firmware::MonotonicClock>()),
        clock_(paced_     ? static_cast<Clock&>(*paced_)
               : virtual_ ? static_cast<Clock&>(*virtual_)
                          : *monotonic_),
        origin_ns_(clock_.now_ns()),
        // Time may run ahead of processing by this much; the pool must hold it plus the frame
        // being cut and the one being processed, or pacing would drop frames.
        lead_ns_(std::max<std::int64_t>(1, static_cast<std::int64_t>(c.frame_pool_frames) - 2) *
                 kSecond),
        player_(std::move(scenario)),
        signal_(player_, origin_ns_),
        chip_(clock_, signal_, chip_options(c, player_.scenario())),
        bus_(chip_, clock_, origin_ns_, player_.faults()),
        driver_(bus_, clock_, driver_config(c)) {
    description_ = "simulated MPU-9250 on " + std::string(c.sim.i2c ? "I2C" : "SPI") +
                   ", scenario '" + player_.scenario().name + "' (" + c.sim.scenario.string() +
                   "), " + time_text(timing);
    if (virtual_) virtual_->set_horizon(origin_ns_ + lead_ns_);
  }

  Clock& clock() noexcept override { return clock_; }
  firmware::AccelSource& source() noexcept override { return driver_; }
  firmware::DriverStatus driver_status() const noexcept override { return driver_.status(); }
  std::string description() const override { return description_; }
  std::int64_t origin_ns() const noexcept override { return origin_ns_; }

  bool virtual_time() const noexcept override { return virtual_ != nullptr; }
  bool wall_paced() const noexcept override { return !virtual_ || paced_; }
  void frames_consumed_until(std::int64_t t_ns) noexcept override { raise_horizon(t_ns); }
  void processing_idle() noexcept override {
    if (virtual_) raise_horizon(virtual_->now_ns());
  }
  void limit_time_to(std::int64_t t_ns) noexcept override {
    if (!virtual_) return;
    const std::lock_guard lock(mutex_);
    limit_ns_ = t_ns;
    if (!released_) virtual_->set_horizon(std::min(virtual_->horizon_ns(), limit_ns_));
  }
  void release_time() noexcept override {
    if (!virtual_) return;
    const std::lock_guard lock(mutex_);
    released_ = true;
    virtual_->clear_horizon();
    if (paced_) paced_->release();
  }

 private:
  static std::string time_text(const SimTiming& timing) {
    if (!timing.virtual_time) return "real time";
    if (timing.speed <= 0.0) return "virtual time";
    std::ostringstream out;
    out << "virtual time at most " << timing.speed << " x real time";
    return out.str();
  }
  static hil_sim::SimMpu9250Options chip_options(const firmware::ServiceConfig& c,
                                                 const hil_sim::Scenario& s) {
    hil_sim::SimMpu9250Options o;
    o.flavor = c.sim.i2c ? hil_sim::SimBusFlavor::i2c : hil_sim::SimBusFlavor::spi;
    o.clock_error = c.sim.clock_error;
    o.i2c_max_read_bytes = c.i2c.max_read_bytes;
    o.seed = s.seed;
    return o;
  }
  static firmware::Mpu9250Config driver_config(const firmware::ServiceConfig& c) {
    firmware::Mpu9250Config d;
    d.bus = c.sim.i2c ? firmware::BusKind::i2c : firmware::BusKind::spi;
    if (c.sim.i2c) d.max_read_bytes = c.i2c.max_read_bytes;
    return d;
  }

  // Only ever forward, never past the run's end, never once released for shutdown.
  void raise_horizon(std::int64_t consumed_ns) noexcept {
    if (!virtual_) return;
    const std::lock_guard lock(mutex_);
    if (released_) return;
    const std::int64_t target = std::min(consumed_ns + lead_ns_, limit_ns_);
    if (target > virtual_->horizon_ns()) virtual_->set_horizon(target);
  }

  std::unique_ptr<VirtualClock> virtual_;
  std::unique_ptr<PacedClock> paced_;  // --speed: the virtual clock, paced to wall time
  std::unique_ptr<firmware::MonotonicClock> monotonic_;
  Clock& clock_;
  std::int64_t origin_ns_;
  std::int64_t lead_ns_;
  hil_sim::ScenarioPlayer player_;
  ScenarioSignal signal_;
  hil_sim::SimMpu9250 chip_;
  ScenarioFaultBus bus_;
  firmware::Mpu9250Driver driver_;
  std::string description_;

  std::mutex mutex_;  // horizon updates: processing thread vs main thread
  std::int64_t limit_ns_ = VirtualClock::kNoHorizon;
  bool released_ = false;
};

}  // namespace

std::unique_ptr<firmware::SensorBackend> make_sim_backend(const firmware::ServiceConfig& config,
                                                          hil_sim::Scenario scenario,
                                                          const SimTiming& timing) {
  return std::make_unique<SimSensorBackend>(config, std::move(scenario), timing);
}

}  // namespace orbitmon::orbitmond
