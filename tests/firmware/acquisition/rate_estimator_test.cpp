// The chip-rate estimator: precision against its stated formula under read-time jitter,
// settling, robustness to resets, the unbiased time line, and exact long-run arithmetic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "rate_estimator.hpp"

namespace orbitmon::firmware::acquisition {
namespace {

constexpr double kRate = 4028.0;  // 4 kHz chip, +0.7 %
constexpr std::int64_t kPeriod = 2'000'000;
constexpr double kJitter = 100e3;  // σ of the read instant, ns
constexpr std::int64_t kStart = 7'000'000'000;

// A chip whose sample k is taken at kStart + k / rate; a read at t sees every sample up to the
// (jittered) instant its FIFO count is taken.
struct Chip {
  double rate = kRate;
  std::int64_t lost = 0;  // samples dropped so far (FIFO overflows)
  std::int64_t taken_by(double t_ns) const {
    return static_cast<std::int64_t>(std::floor((t_ns - kStart) * 1e-9 * rate)) + 1;
  }
  std::int64_t delivered_by(double t_ns) const { return taken_by(t_ns) - lost; }
};

// σ_t·√12 / (T·√N): jitter plus the uniform ±½-sample quantisation of the count.
double predicted_rel_std(double jitter_ns, double span_s, double pairs) {
  const double q = 1e9 / (kRate * std::sqrt(12.0));
  const double sigma_t = 1e-9 * std::hypot(jitter_ns, q);
  return sigma_t * std::sqrt(12.0) / (span_s * std::sqrt(pairs));
}

RateEstimatorConfig config() {
  RateEstimatorConfig c;
  c.window_s = 20.0;
  c.max_pairs = 16384;
  return c;
}

void feed(RateEstimator& est, const Chip& chip, std::mt19937_64& rng, std::int64_t from_ns,
          std::int64_t to_ns, double jitter_ns = kJitter) {
  std::normal_distribution<double> jitter(0.0, jitter_ns);
  for (std::int64_t t = from_ns; t < to_ns; t += kPeriod) {
    est.add(t, chip.delivered_by(static_cast<double>(t) + jitter(rng)));
  }
}

TEST(RateEstimator, PrecisionMatchesTheStatedFormulaUnderJitter) {
  const double expected = predicted_rel_std(kJitter, 20.0, 10000.0);
  EXPECT_LT(expected, 3e-7);  // the precision the docs state: ~2.1e-7 for a 20 s window
  double sum_sq = 0.0;
  constexpr int kTrials = 24;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::mt19937_64 rng(100 + static_cast<std::uint64_t>(trial));
    RateEstimator est(config());
    est.begin_segment();
    const Chip chip;
    feed(est, chip, rng, kStart, kStart + 30'000'000'000);  // window full and sliding
    ASSERT_TRUE(est.settled());
    const double err = est.rate_hz() / kRate - 1.0;
    EXPECT_LT(std::abs(err), 5.0 * expected) << "trial " << trial;
    // The estimator's own standard error agrees with the formula.
    EXPECT_NEAR(est.rel_std() / expected, 1.0, 0.15) << "trial " << trial;
    sum_sq += err * err;
  }
  const double rms = std::sqrt(sum_sq / kTrials);
  EXPECT_GT(rms, 0.5 * expected);
  EXPECT_LT(rms, 1.6 * expected);
}

TEST(RateEstimator, UsesNominalUntilUsableAndSettlesAfterTheSettleSpan) {
  std::mt19937_64 rng(1);
  RateEstimator est(config());
  EXPECT_DOUBLE_EQ(est.rate_hz(), 4000.0);
  est.begin_segment();
  const Chip chip;
  feed(est, chip, rng, kStart, kStart + 10 * kPeriod);
  EXPECT_FALSE(est.usable());
  EXPECT_DOUBLE_EQ(est.rate_hz(), 4000.0);
  feed(est, chip, rng, kStart + 10 * kPeriod, kStart + 1'000'000'000);
  EXPECT_TRUE(est.usable());
  EXPECT_FALSE(est.settled());
  EXPECT_NEAR(est.rate_hz() / kRate, 1.0, 1e-4);  // ~5σ after 1 s
  feed(est, chip, rng, kStart + 1'000'000'000, kStart + 9'900'000'000);
  EXPECT_FALSE(est.settled());  // span below 10 s
  feed(est, chip, rng, kStart + 9'900'000'000, kStart + 10'100'000'000);
  EXPECT_TRUE(est.settled());
}

// With resets the slope comes from within segments only: σ_t·√12 / √(Σ_s N_s·T_s²).
double predicted_rel_std_segments(double jitter_ns, double segment_s, double segments) {
  const double pairs = segment_s * 1e9 / static_cast<double>(kPeriod);
  return predicted_rel_std(jitter_ns, segment_s, pairs) / std::sqrt(segments);
}

TEST(RateEstimator, ResetsKeepTheSlopeAndStaySettled) {
  std::mt19937_64 rng(2);
  RateEstimator est(config());
  est.begin_segment();
  Chip chip;
  std::int64_t t = kStart;
  feed(est, chip, rng, t, t + 12'000'000'000);
  t += 12'000'000'000;
  ASSERT_TRUE(est.settled());
  std::uniform_int_distribution<int> lost(20, 400);
  for (int gap = 0; gap < 8; ++gap) {  // an overflow every 5 s: no new warm-up after any
    chip.lost += lost(rng);
    est.begin_segment();
    feed(est, chip, rng, t, t + 5'000'000'000);
    t += 5'000'000'000;
    EXPECT_TRUE(est.settled()) << "gap " << gap;
  }
  const double expected = predicted_rel_std_segments(kJitter, 5.0, 4.0);  // 4 segments in 20 s
  EXPECT_NEAR(est.rel_std() / expected, 1.0, 0.2);
  EXPECT_LT(std::abs(est.rate_hz() / kRate - 1.0), 5.0 * est.rel_std());
  // Right after a reset the new segment's time line rests on one read: within its jitter.
  chip.lost += 123;
  est.begin_segment();
  est.add(t, chip.delivered_by(static_cast<double>(t)));
  const double truth =
      (static_cast<double>(t + 1'000'000) - kStart) * 1e-9 * kRate - static_cast<double>(chip.lost);
  const SamplePosition x = est.position_at(t + 1'000'000);
  EXPECT_NEAR(static_cast<double>(x.index) + x.frac, truth, 1.0);
}

TEST(RateEstimator, FrequentResetsCostPrecisionButNotBias) {
  std::mt19937_64 rng(7);
  RateEstimator est(config());
  est.begin_segment();
  Chip chip;
  std::int64_t t = kStart;
  feed(est, chip, rng, t, t + 12'000'000'000);
  t += 12'000'000'000;
  for (int gap = 0; gap < 100; ++gap) {  // more segments than slots: the oldest leave
    chip.lost += 37;
    est.begin_segment();
    feed(est, chip, rng, t, t + 200'000'000);
    t += 200'000'000;
  }
  EXPECT_LE(est.segments(), 64u);
  EXPECT_TRUE(est.usable());
  // 64 segments of 0.2 s: 100× less slope information than one 20 s stretch, and said so.
  EXPECT_NEAR(est.rel_std() / predicted_rel_std_segments(kJitter, 0.2, 64.0), 1.0, 0.2);
  EXPECT_FALSE(est.settled());
  EXPECT_LT(std::abs(est.rate_hz() / kRate - 1.0), 5.0 * est.rel_std());
}

TEST(RateEstimator, TimeLineIsUnbiasedAfterTheHalfSampleCorrection) {
  std::mt19937_64 rng(3);
  RateEstimator est(config());
  est.begin_segment();
  const Chip chip;
  feed(est, chip, rng, kStart, kStart + 20'000'000'000);
  // Position sampled at t is (t − start)·rate exactly when the line is right.
  double worst = 0.0;
  for (std::int64_t t = kStart + 19'000'000'000; t < kStart + 20'000'000'000; t += 1'234'567) {
    const SamplePosition x = est.position_at(t);
    const double truth = (static_cast<double>(t) - kStart) * 1e-9 * kRate;
    worst = std::max(worst, std::abs(static_cast<double>(x.index) + x.frac - truth));
  }
  EXPECT_LT(worst, 0.02);  // samples: 5 µs at 4 kHz
}

TEST(RateEstimator, CountErrorFlagsASilentLossBeyondItsSpread) {
  std::mt19937_64 rng(4);
  RateEstimator est(config());
  est.begin_segment();
  Chip chip;
  feed(est, chip, rng, kStart, kStart + 12'000'000'000);
  const std::int64_t t = kStart + 12'000'000'000;
  const double spread = est.count_error_std(t);
  EXPECT_LT(spread, 0.8);  // samples: jitter 100 µs ≈ 0.4 samples, plus quantisation
  EXPECT_LT(std::abs(est.count_error(t, chip.delivered_by(static_cast<double>(t)))), 5 * spread);
  chip.lost += 8;
  EXPECT_NEAR(est.count_error(t, chip.delivered_by(static_cast<double>(t))), -8.0, 5 * spread);
}

TEST(RateEstimator, SlidingWindowFollowsARateChange) {
  std::mt19937_64 rng(5);
  RateEstimator est(config());
  est.begin_segment();
  Chip chip;
  feed(est, chip, rng, kStart, kStart + 20'000'000'000);
  // The clock steps by 1000 ppm (a new segment keeps the counts consistent): after one window
  // only the new rate is left.
  chip.rate = kRate * 1.001;
  chip.lost = 0;
  est.begin_segment();
  const std::int64_t t0 = kStart + 20'000'000'000;
  std::normal_distribution<double> jitter(0.0, kJitter);
  for (std::int64_t t = t0; t < t0 + 20'500'000'000; t += kPeriod) {
    const double since = (static_cast<double>(t) + jitter(rng) - t0) * 1e-9;
    est.add(t, 1'000'000 + static_cast<std::int64_t>(std::floor(since * chip.rate)));
  }
  EXPECT_NEAR(est.rate_hz() / chip.rate, 1.0, 1e-6);
}

TEST(RateEstimator, ExactSumsDoNotDriftOverHours) {
  std::mt19937_64 rng(6);
  RateEstimator est(config());
  est.begin_segment();
  const Chip chip;
  const std::int64_t hours = 2 * 3'600'000'000'000;  // 3.6 million reads
  feed(est, chip, rng, kStart, kStart + hours);
  const double expected = predicted_rel_std(kJitter, 20.0, 10000.0);
  EXPECT_LT(std::abs(est.rate_hz() / kRate - 1.0), 5.0 * expected);
  EXPECT_NEAR(est.rel_std() / expected, 1.0, 0.15);
  const std::int64_t t = kStart + hours;
  const SamplePosition x = est.position_at(t);
  const double truth = (static_cast<double>(t) - kStart) * 1e-9 * kRate;
  EXPECT_NEAR(static_cast<double>(x.index - static_cast<std::int64_t>(truth)) + x.frac -
                  (truth - std::floor(truth)),
              0.0, 0.05);
}

}  // namespace
}  // namespace orbitmon::firmware::acquisition
