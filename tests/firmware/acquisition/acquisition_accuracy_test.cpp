// Issue 4's accuracy test: a 15.37 Hz orbit through a chip whose clock is 0.7 % fast comes out of
// the frames, after at most 30 s of rate-estimate warm-up, with a fitted frequency within 2·10⁻⁵
// (relative) of the truth, and with time stamps that match the chip's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "acquisition_rig.hpp"
#include "orbitmon/core/analysis_config.hpp"
#include "orbitmon/core/sine_fit.hpp"

namespace orbitmon::firmware::testing {
namespace {

constexpr double kBound = 2e-5;
constexpr double kWarmUpS = 30.0;

// CRLB of the relative frequency error for one frame (DESIGN.md §5), with the chip noise
// before filtering (conservative: the anti-alias filter removes part of it) plus quantisation.
double crlb_rel_std(const FakeChip& chip, double n) {
  const double sigma_g = std::hypot(chip.noise_lsb, 1.0 / std::sqrt(12.0)) / 2048.0;
  double snr = 0.0;
  for (const double a : chip.amplitude_g) snr += a * a / (sigma_g * sigma_g);
  const double var_omega = 24.0 / (n * (n * n - 1.0) * snr);  // rad²/sample²
  return std::sqrt(var_omega) * kOutputRateHz / (2.0 * std::numbers::pi) / chip.frequency_hz;
}

class AcquisitionAccuracy : public ::testing::TestWithParam<double> {};

TEST_P(AcquisitionAccuracy, FrequencyWithin2e5AfterWarmUp) {
  FakeChip chip;
  chip.clock_error = GetParam();
  // The statistical floor is far below the bound, so the bound tests the time base alone.
  const double crlb = crlb_rel_std(chip, 2048.0);
  ASSERT_LT(5.0 * crlb, 0.25 * kBound) << "noise too high for this test to mean anything";

  Rig rig(chip);
  core::SineFitter fitter{core::AnalysisConfig{}};
  std::int64_t origin = -1;
  int checked = 0;
  double worst_rel = 0.0, worst_dt = 0.0, last_not_settled_s = -1.0;
  rig.run_for(90.0, [&](const AcquiredFrame& f) {
    if (origin < 0) origin = f.frame.start_time_ns;
    const double at_s = 1e-9 * static_cast<double>(f.frame.start_time_ns - origin);
    if (f.has(frame_flags::rate_not_settled)) last_not_settled_s = at_s;
    if (at_s < kWarmUpS) return;
    EXPECT_EQ(f.flags, 0) << "frame at " << at_s << " s";
    const core::SineFit fit =
        fitter.fit(f.frame.samples, f.frame.sample_rate_hz, {true, true, false});
    ASSERT_TRUE(fit.valid);
    const double rel = fit.frequency_hz / chip.frequency_hz - 1.0;
    EXPECT_LT(std::abs(rel), kBound) << "frame at " << at_s << " s";
    worst_rel = std::max(worst_rel, std::abs(rel));
    // Time stamps: the fitted phase at the frame's centre matches the truth at that time.
    const double dt = timing_error_s(f, fit, 0, chip);
    EXPECT_LT(std::abs(dt), 20e-6) << "frame at " << at_s << " s";
    worst_dt = std::max(worst_dt, std::abs(dt));
    ++checked;
  });
  EXPECT_GE(checked, 59);
  EXPECT_GE(last_not_settled_s, 0.0);       // the warm-up is flagged...
  EXPECT_LT(last_not_settled_s, kWarmUpS);  // ...and over within 30 s
  const AcquisitionStats s = rig.acquisition.counters().snapshot();
  EXPECT_NEAR(s.chip_rate_hz / chip.true_rate_hz(), 1.0, 1e-6);
  EXPECT_EQ(s.missing_samples, 0u);
  std::printf(
      "clock error %+.1f %%: worst |f/f0-1| %.2e (bound %.0e, CRLB %.1e), worst time "
      "error %.2f us, warm-up flagged until %.0f s\n",
      100.0 * chip.clock_error, worst_rel, kBound, crlb, 1e6 * worst_dt, last_not_settled_s);
}

INSTANTIATE_TEST_SUITE_P(ChipClockErrors, AcquisitionAccuracy, ::testing::Values(0.007, -0.009));

}  // namespace
}  // namespace orbitmon::firmware::testing
