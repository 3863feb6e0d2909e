// The anti-alias filter and fractional resampler: passband flatness, alias rejection, zero delay
// and unit DC gain, on a chip clock 0.7 % fast (the output grid is exactly 2048 Hz).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "resampler.hpp"
#include "sample_history.hpp"

namespace orbitmon::firmware::acquisition {
namespace {

constexpr double kChipRate = 4028.0;
constexpr double kPi = std::numbers::pi;

// Resamples a tone of amplitude 1 at `tone_hz` (chip time) onto the 2048 Hz grid.
struct ToneRun {
  std::vector<double> t_s, y;
};
ToneRun resample_tone(double tone_hz, std::size_t outputs, double phase = 0.4) {
  const Resampler rs{LowpassSpec{}};
  SampleHistory history(1024);
  history.restart(0);
  ToneRun run;
  std::int64_t pushed = 0;
  const double step = kChipRate / 2048.0;
  const double x0 = 200.25;  // chip samples: room for the filter's left half
  for (std::size_t j = 0; j < outputs; ++j) {
    const double x = x0 + static_cast<double>(j) * step;
    const SamplePosition pos = SamplePosition::at(0, x);
    while (!rs.can_evaluate(history, pos)) {
      const double v =
          std::sin(2.0 * kPi * tone_hz * static_cast<double>(pushed) / kChipRate + phase);
      history.push({v, -v, 0.5 * v}, 0, 25.0);
      ++pushed;
    }
    run.t_s.push_back(x / kChipRate);
    run.y.push_back(rs.evaluate(history, pos)[0]);
  }
  return run;
}

// Least-squares amplitude of the component at `hz`.
double amplitude_at(const ToneRun& run, double hz) {
  double cc = 0, ss = 0, cs = 0, yc = 0, ys = 0;
  for (std::size_t k = 0; k < run.y.size(); ++k) {
    const double c = std::cos(2.0 * kPi * hz * run.t_s[k]);
    const double s = std::sin(2.0 * kPi * hz * run.t_s[k]);
    cc += c * c;
    ss += s * s;
    cs += c * s;
    yc += run.y[k] * c;
    ys += run.y[k] * s;
  }
  const double det = cc * ss - cs * cs;
  const double a = (yc * ss - ys * cs) / det;
  const double b = (ys * cc - yc * cs) / det;
  return std::hypot(a, b);
}

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

double db(double ratio) {
  return 20.0 * std::log10(ratio);
}

TEST(Resampler, PassesA500HzToneWithin0p1dB) {
  const ToneRun run = resample_tone(500.0, 8192);
  EXPECT_LT(std::abs(db(amplitude_at(run, 500.0))), 0.1);
  EXPECT_LT(std::abs(db(amplitude_at(run, 500.0))), 0.001);  // what it actually does
}

TEST(Resampler, AttenuatesA1500HzToneByAtLeast60dB) {
  // 1500 Hz would alias to 548 Hz; everything that comes out is leakage through the stopband.
  const ToneRun run = resample_tone(1500.0, 8192);
  const double attenuation = -db(rms(run.y) / std::sqrt(0.5));
  EXPECT_GE(attenuation, 60.0);
  EXPECT_GE(attenuation, 85.0);  // what it actually does
}

// |H(f)| of the fractional-delay filter for an output at offset `frac`, with the row
// interpolation the resampler does.
double response(const PolyphaseKernel& k, double frac, double hz, double rate_hz) {
  const double phase = frac * static_cast<double>(k.phases());
  const auto p = static_cast<std::size_t>(phase);
  const double mu = phase - static_cast<double>(p);
  std::complex<double> h = 0.0;
  for (std::size_t m = 0; m < k.taps(); ++m) {
    const double w = k.row(p)[m] + mu * (k.row(p + 1)[m] - k.row(p)[m]);
    const double d = frac + k.half_length() - 1.0 - static_cast<double>(m);
    h += w * std::polar(1.0, -2.0 * kPi * hz / rate_hz * d);
  }
  return std::abs(h);
}

TEST(Resampler, ResponseIsFlatToThePassbandAndDeepBeyondTheStopband) {
  const PolyphaseKernel k{LowpassSpec{}};
  double ripple_db = 0.0, worst_stop_db = -1000.0;
  for (const double rate : {3960.0, 4000.0, 4040.0}) {  // the chip clock's ±1 %
    for (const double frac : {0.0, 0.3, 0.5, 1.0 / 512.0, 0.999}) {
      for (double f = 0.0; f <= 850.0; f += 5.0) {
        ripple_db = std::max(ripple_db, std::abs(db(response(k, frac, f, rate))));
      }
      // Stopband in Hz scales with the chip rate: 1000 Hz nominal is 1010 Hz at +1 %.
      for (double f = 1000.0 * rate / 4000.0; f <= 0.5 * rate; f += 2.0) {
        worst_stop_db = std::max(worst_stop_db, db(response(k, frac, f, rate)));
      }
    }
  }
  EXPECT_LT(ripple_db, 0.01);
  EXPECT_LT(worst_stop_db, -85.0);
  RecordProperty("passband_ripple_db", std::to_string(ripple_db));
  RecordProperty("stopband_worst_db", std::to_string(worst_stop_db));
  RecordProperty("taps", std::to_string(k.taps()));
}

TEST(Resampler, HasNoDelayAndUnitDcGain) {
  // A 20 Hz tone comes out at the time of its position: no group delay to account for.
  const ToneRun run = resample_tone(20.0, 4096, 0.4);
  double worst = 0.0;
  for (std::size_t k = 0; k < run.y.size(); ++k) {
    worst = std::max(worst, std::abs(run.y[k] - std::sin(2.0 * kPi * 20.0 * run.t_s[k] + 0.4)));
  }
  EXPECT_LT(worst, 1e-4);  // passband ripple ~3e-5; one sample of delay would be 3e-2
  const ToneRun dc = resample_tone(0.0, 1024, 0.5 * kPi);
  for (const double v : dc.y) ASSERT_NEAR(v, 1.0, 1e-12);
}

TEST(Resampler, NeedsHistoryOnBothSidesOfThePosition) {
  const Resampler rs{LowpassSpec{}};
  SampleHistory history(1024);
  history.restart(1000);
  const int h = rs.half_length();
  for (int i = 0; i < 2 * h; ++i) history.push({0.0, 0.0, 0.0}, 0, 0.0);
  EXPECT_TRUE(rs.can_evaluate(history, {1000 + h - 1, 0.0}));
  EXPECT_FALSE(rs.can_evaluate(history, {1000 + h - 2, 0.9}));  // left edge before the segment
  EXPECT_FALSE(rs.can_evaluate(history, {1000 + h, 0.0}));      // right edge not yet read
}

}  // namespace
}  // namespace orbitmon::firmware::acquisition
