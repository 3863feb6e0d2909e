// The data-ready rate estimate from libgpiod-style batches: at most 16 consecutive edges per
// batch, arbitrary gaps (dropped edges) between batches.

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "data_ready_gpio.hpp"

namespace orbitmon::firmware {
namespace {

// Edges of a `rate_hz` train, read in batches of 16 with `skip` edges lost between batches.
void feed(EdgeRateEstimator& est, double rate_hz, int batches, std::mt19937_64& rng) {
  const double period_ns = 1e9 / rate_hz;
  std::uniform_int_distribution<int> skip(1, 40);
  std::normal_distribution<double> jitter(0.0, 2000.0);  // 2 µs interrupt latency
  std::int64_t edge = 0;
  std::vector<std::int64_t> batch;
  for (int b = 0; b < batches; ++b) {
    batch.clear();
    for (int i = 0; i < 16; ++i, ++edge) {
      batch.push_back(
          static_cast<std::int64_t>(static_cast<double>(edge) * period_ns + jitter(rng)));
    }
    est.add_batch(batch);
    edge += skip(rng);
  }
}

TEST(EdgeRateEstimator, MeasuresTheChipRateFromBatchesWithGaps) {
  std::mt19937_64 rng(7);
  EdgeRateEstimator est;
  EXPECT_EQ(est.rate_hz(), 0.0);
  feed(est, 8056.0, 2000, rng);  // an 8 kHz clock 0.7 % fast
  // 15 periods per batch, 2 µs jitter on each end: ~0.1 % per batch, averaged over > 500.
  EXPECT_NEAR(est.rate_hz(), 8056.0, 1.0);
  EXPECT_EQ(est.rejected_batches(), 0u);
}

TEST(EdgeRateEstimator, RejectsBatchesThatMissedAnEdgeInside) {
  std::mt19937_64 rng(3);
  EdgeRateEstimator est(100'000'000);  // 0.1 s windows
  feed(est, 8000.0, 1000, rng);
  ASSERT_NEAR(est.rate_hz(), 8000.0, 2.0);
  std::vector<std::int64_t> sparse;
  for (int i = 0; i < 16; ++i) sparse.push_back(i * 250'000);  // every other edge: 4 kHz
  est.add_batch(sparse);
  EXPECT_EQ(est.rejected_batches(), 1u);
  const std::vector<std::int64_t> backwards{1000, 500};
  est.add_batch(backwards);
  EXPECT_EQ(est.rejected_batches(), 2u);
  EXPECT_NEAR(est.rate_hz(), 8000.0, 2.0);
}

TEST(EdgeRateEstimator, IgnoresSingleEdges) {
  EdgeRateEstimator est(1);
  const std::vector<std::int64_t> one{42};
  est.add_batch(one);
  EXPECT_EQ(est.rate_hz(), 0.0);
  EXPECT_EQ(est.rejected_batches(), 0u);
}

}  // namespace
}  // namespace orbitmon::firmware
