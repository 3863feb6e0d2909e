// Faults land in exactly the frames that contain them: a late wake-up that overflows the FIFO,
// a driver-reported overflow, a sensor fault spanning frames, saturation, and samples lost
// without any flag. After each gap the time base is re-synced without shifting time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "acquisition_rig.hpp"
#include "orbitmon/core/analysis_config.hpp"
#include "orbitmon/core/sine_fit.hpp"

namespace orbitmon::firmware::testing {
namespace {

namespace ff = frame_flags;

TEST(AcquisitionFaults, FramesAreFlaggedExactlyWhereFaultsWereInjected) {
  const FakeChip chip;
  Rig rig(chip);
  std::int64_t origin = -1;
  rig.run_for(2.0, [&](const AcquiredFrame& f) {
    if (origin < 0) origin = f.frame.start_time_ns;
  });
  ASSERT_GE(origin, 0);
  // Frame m covers [origin + m s, origin + (m+1) s).
  const auto at = [&](double s) { return origin + static_cast<std::int64_t>(s * 1e9); };
  rig.clock.oversleep_once(at(40.5), 15'000'000);  // FIFO holds ~10 ms: it overflows
  rig.source.inject_overflow(at(45.5));
  rig.source.inject_sensor_fault(at(50.3), at(52.6));
  rig.source.inject_saturation(at(55.5), at(55.505));
  rig.source.inject_silent_drop(at(58.5), 20);

  const std::map<std::int64_t, std::uint16_t> expected{
      {40, ff::overflow | ff::resync | ff::samples_missing},
      {45, ff::overflow | ff::resync | ff::samples_missing},
      {50, ff::sensor_fault | ff::samples_missing},
      {51, ff::sensor_fault | ff::samples_missing},
      {52, ff::sensor_fault | ff::samples_missing | ff::resync},
      {55, ff::saturated},
      {58, ff::resync | ff::samples_missing},
  };
  core::SineFitter fitter{core::AnalysisConfig{}};
  int checked = 0;
  double worst_dt = 0.0;
  rig.run_for(68.0, [&](const AcquiredFrame& f) {
    const std::int64_t m = (f.frame.start_time_ns - origin) / 1'000'000'000;
    ASSERT_EQ(f.frame.start_time_ns, origin + m * 1'000'000'000);  // the grid never shifts
    if (m < 12) return;                                            // rate warm-up
    const auto e = expected.find(m);
    const std::uint16_t want = e == expected.end() ? 0 : e->second;
    EXPECT_EQ(f.flags, want) << "frame " << m;
    EXPECT_EQ(f.missing_samples > 0, (want & ff::samples_missing) != 0) << "frame " << m;
    if (m == 51) {
      EXPECT_EQ(f.missing_samples, 2048u);
    }
    if (want != 0) return;
    // Clean frames, including those right after each re-sync, keep time and frequency.
    const core::SineFit fit =
        fitter.fit(f.frame.samples, f.frame.sample_rate_hz, {true, true, false});
    ASSERT_TRUE(fit.valid);
    EXPECT_LT(std::abs(fit.frequency_hz / chip.frequency_hz - 1.0), 2e-5) << "frame " << m;
    const double dt = timing_error_s(f, fit, 0, chip);
    EXPECT_LT(std::abs(dt), 20e-6) << "frame " << m;
    worst_dt = std::max(worst_dt, std::abs(dt));
    ++checked;
  });
  EXPECT_GE(checked, 50);

  const AcquisitionStats s = rig.acquisition.counters().snapshot();
  EXPECT_EQ(s.missed_deadlines, 1u);
  EXPECT_GE(s.wake_latency_max_ns, 15'000'000);
  EXPECT_EQ(s.fifo_overflows, 2u);
  EXPECT_EQ(s.silent_gaps, 1u);
  EXPECT_EQ(s.resyncs, 4u);
  EXPECT_NEAR(static_cast<double>(s.sensor_fault_reads), 2.3 / 0.002, 1.0);
  EXPECT_GT(s.saturated_samples, 15u);  // 5 ms at 4 kHz
  EXPECT_LT(s.saturated_samples, 25u);
  EXPECT_EQ(s.frames_dropped, 0u);
  std::printf("worst time error in clean frames %.2f us; missing samples %llu\n", 1e6 * worst_dt,
              static_cast<unsigned long long>(s.missing_samples));
}

TEST(AcquisitionFaults, ASensorThatNeverAnswersStillYieldsFlaggedFrames) {
  FakeChip chip;
  Rig rig(chip);
  rig.source.inject_sensor_fault(0, chip.start_ns + 4'000'000'000);
  int frames = 0;
  rig.run_for(3.5, [&](const AcquiredFrame& f) {
    EXPECT_TRUE(f.has(frame_flags::sensor_fault));
    EXPECT_EQ(f.missing_samples, 2048u);
    EXPECT_TRUE(std::isnan(f.frame.temperature_c));
    ++frames;
  });
  EXPECT_EQ(frames, 3);  // the frame stream is a heartbeat even without a chip
}

TEST(AcquisitionFaults, AFullPoolDropsNewestFramesAndCountsThem) {
  const FakeChip chip;
  Rig rig(chip, virtual_time_config(), 4);
  rig.run_for(12.0, {}, /*drain=*/false);  // nobody consumes
  AcquisitionStats s = rig.acquisition.counters().snapshot();
  EXPECT_EQ(s.frames_completed, 11u);
  EXPECT_EQ(s.frames_published, 4u);
  EXPECT_EQ(s.frames_dropped, 7u);
  EXPECT_EQ(rig.pool.dropped(), 7u);
  std::vector<std::uint64_t> sequences;
  rig.drain([&](const AcquiredFrame& f) { sequences.push_back(f.sequence); });
  EXPECT_EQ(sequences, (std::vector<std::uint64_t>{0, 1, 2, 3}));  // the oldest survive
  rig.run_for(2.0, [&](const AcquiredFrame& f) { sequences.push_back(f.sequence); });
  ASSERT_EQ(sequences.size(), 6u);
  EXPECT_EQ(sequences[4], 11u);  // the sequence gap shows the consumer what it lost
  EXPECT_EQ(sequences[5], 12u);
  s = rig.acquisition.counters().snapshot();
  EXPECT_EQ(s.frames_completed, s.frames_published + s.frames_dropped);
}

}  // namespace
}  // namespace orbitmon::firmware::testing
