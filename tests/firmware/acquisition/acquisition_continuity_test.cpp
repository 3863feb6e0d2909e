// 600 virtual seconds without faults: every 2048 Hz sample that has fallen due is produced and
// none is missing, every chip sample is used, frames are contiguous and exactly 1 s apart.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "acquisition_rig.hpp"

namespace orbitmon::firmware::testing {
namespace {

TEST(AcquisitionContinuity, NoSampleMissedOver600VirtualSeconds) {
  const FakeChip chip;
  Rig rig(chip);
  struct Seen {
    std::uint64_t sequence;
    std::int64_t start_ns;
    std::uint16_t flags;
    std::uint32_t missing;
    double rate_hz, temperature_c;
  };
  std::vector<Seen> frames;
  frames.reserve(620);
  rig.run_for(600.0, [&](const AcquiredFrame& f) {
    frames.push_back({f.sequence, f.frame.start_time_ns, f.flags, f.missing_samples,
                      f.frame.sample_rate_hz, f.frame.temperature_c});
  });
  const AcquisitionStats s = rig.acquisition.counters().snapshot();
  ASSERT_GE(frames.size(), 598u);
  const std::int64_t origin = frames.front().start_ns;

  // Output sample j (time origin + j/2048 s) is produced once the read time passes it by the
  // fixed output delay; the last read happened at the clock's current time.
  const std::int64_t last_read = rig.clock.now_ns();
  const auto due = static_cast<std::uint64_t>(std::floor(
                       static_cast<double>(last_read - rig.acquisition.output_delay_ns() - origin) *
                       kOutputRateHz * 1e-9)) +
                   1;
  EXPECT_LE(s.output_samples > due ? s.output_samples - due : due - s.output_samples, 1u);
  EXPECT_EQ(s.missing_samples, 0u);
  EXPECT_EQ(s.late_samples, 0u);
  EXPECT_EQ(s.frames_dropped, 0u);
  EXPECT_EQ(s.frames_completed, s.output_samples / 2048);
  EXPECT_EQ(s.frames_published, frames.size());
  EXPECT_EQ(s.fifo_overflows + s.silent_gaps + s.resyncs + s.missed_deadlines, 0u);
  // Every chip sample taken reached the resampler.
  EXPECT_EQ(rig.source.lost(), 0);
  EXPECT_EQ(static_cast<std::int64_t>(s.input_samples), rig.source.delivered());

  double rate_sq = 0.0;
  std::size_t settled = 0;
  for (std::size_t m = 0; m < frames.size(); ++m) {
    const Seen& f = frames[m];
    ASSERT_EQ(f.sequence, m);
    ASSERT_EQ(f.start_ns, origin + static_cast<std::int64_t>(m) * 1'000'000'000);
    ASSERT_EQ(f.missing, 0u);
    if (m >= 12) {  // settled within ~10 s of data
      ASSERT_EQ(f.flags, 0) << "frame " << m;
      // Each frame's true rate wanders by ppm as the sliding-window time line is refined
      // (≈1e-6 rms here); the frame reports it. Far inside the 2e-5 frequency budget.
      const double rel = f.rate_hz / kOutputRateHz - 1.0;
      ASSERT_LT(std::abs(rel), 1e-5) << "frame " << m;
      rate_sq += rel * rel;
      ++settled;
    }
    // Mean temperature of the chip samples behind the frame (the truth ramps 0.01 °C/s).
    const double centre_s = 1e-9 * static_cast<double>(f.start_ns - chip.start_ns) + 0.5;
    ASSERT_NEAR(f.temperature_c, chip.temperature_c + chip.temperature_slope_c_per_s * centre_s,
                0.01);
  }
  const double rate_rms = std::sqrt(rate_sq / static_cast<double>(settled));
  EXPECT_LT(rate_rms, 3e-6);
  std::printf("frame sample-rate wander: %.2e rms relative to 2048 Hz\n", rate_rms);
}

}  // namespace
}  // namespace orbitmon::firmware::testing
