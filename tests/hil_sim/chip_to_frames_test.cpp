// Issue 4's acquisition accuracy test end to end through the simulated chip: a 15.37 Hz orbit
// through a simulated MPU-9250 whose clock runs 0.7 % fast, read by the real driver over the
// simulated SPI bus and turned into frames by the real acquisition loop on virtual time. After at
// most 30 s of rate-estimate warm-up every frame's fitted frequency is within 2·10⁻⁵ (relative)
// of the truth and no sample is missing.
#include <gtest/gtest.h>

#include <cmath>

#include "mpu9250_driver.hpp"
#include "orbitmon/core/sine_fit.hpp"
#include "orbitmon/firmware/acquisition_thread.hpp"
#include "orbitmon/firmware/frame_pool.hpp"
#include "orbitmon/hil_sim/chip_signal.hpp"
#include "orbitmon/hil_sim/sim_mpu9250.hpp"
#include "orbitmon/hil_sim/virtual_clock.hpp"

namespace orbitmon::hil_sim {
namespace {

constexpr double kFrequencyHz = 15.37;
constexpr double kBound = 2e-5;
constexpr double kWarmUpS = 30.0;

class ChipToFrames : public ::testing::TestWithParam<SimBusFlavor> {};

TEST_P(ChipToFrames, FrequencyWithin2e5AfterWarmUpThroughAFastChipClock) {
  // Noise is the int16 quantisation only (σ = 4.8e-3/√12 m/s² against 20 m/s²): the one-frame
  // CRLB of f/f0 is ≈ 1e-9, so the bound tests the driver, rate estimate and resampler alone.
  SineSignal signal({9.81, 0.0, 0.0}, {20.0, 12.0, 0.0}, kFrequencyHz, {0.0, 1.2, 0.0});
  VirtualClock clock(1'000'000'000);
  SimMpu9250Options options;
  options.flavor = GetParam();
  options.clock_error = 0.007;
  SimMpu9250 chip(clock, signal, options);
  firmware::Mpu9250Config driver_config;
  driver_config.bus =
      GetParam() == SimBusFlavor::spi ? firmware::BusKind::spi : firmware::BusKind::i2c;
  driver_config.max_read_bytes = GetParam() == SimBusFlavor::spi ? 4096 : 32;
  firmware::Mpu9250Driver driver(chip, clock, driver_config);
  firmware::AcquisitionConfig acquisition_config;
  acquisition_config.realtime = false;  // virtual time: the loop never really sleeps
  firmware::FramePool pool(8, static_cast<Eigen::Index>(acquisition_config.frame_samples));
  firmware::AcquisitionThread acquisition(driver, clock, pool, acquisition_config);

  core::SineFitter fitter{core::AnalysisConfig{}};
  std::int64_t origin = -1;
  int checked = 0;
  const std::int64_t end = clock.now_ns() + 62'000'000'000;
  while (clock.now_ns() < end) {
    acquisition.run_inline(64);  // 128 ms of virtual time
    while (const firmware::AcquiredFrame* f = pool.pop()) {
      if (origin < 0) origin = f->frame.start_time_ns;
      const double at_s = 1e-9 * static_cast<double>(f->frame.start_time_ns - origin);
      if (at_s >= kWarmUpS) {
        EXPECT_EQ(f->flags, 0) << "frame at " << at_s << " s";
        EXPECT_EQ(f->missing_samples, 0u) << "frame at " << at_s << " s";
        const core::SineFit fit =
            fitter.fit(f->frame.samples, f->frame.sample_rate_hz, {true, true, false});
        EXPECT_TRUE(fit.valid);
        EXPECT_LT(std::abs(fit.frequency_hz / kFrequencyHz - 1.0), kBound)
            << "frame at " << at_s << " s";
        ++checked;
      }
      pool.release(f);
    }
  }
  EXPECT_GE(checked, 30);
  EXPECT_EQ(pool.dropped(), 0u);
}

INSTANTIATE_TEST_SUITE_P(BothBuses, ChipToFrames,
                         ::testing::Values(SimBusFlavor::spi, SimBusFlavor::i2c));

}  // namespace
}  // namespace orbitmon::hil_sim
