// After warm-up the acquisition loop performs no heap allocation at all, through every path:
// steady state, FIFO overflow, sensor fault, silent loss, re-sync, frame hand-off and a full
// pool (issue 4). Also measures libsoxr, the resampler considered first (docs/acquisition.md).
#include <gtest/gtest.h>
#include <soxr.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <vector>

#include "../acquisition_rig.hpp"
#include "counting_allocator.hpp"

namespace orbitmon::firmware::testing {
namespace {

using orbitmon::testing::allocation_counting_available;
using orbitmon::testing::AllocationCounter;

TEST(AcquisitionAllocation, NoHeapAllocationInTheSteadyStateLoop) {
  if (!allocation_counting_available()) {
    GTEST_SKIP() << "sanitizer runtime owns malloc; the release build runs this test";
  }
  const FakeChip chip;
  Rig rig(chip, virtual_time_config(), 4);
  const auto at = [&](double s) { return rig.clock.now_ns() + static_cast<std::int64_t>(s * 1e9); };
  // Warm-up exercises every path once, then the same faults again while counting.
  for (const double base : {0.0, 20.0}) {
    rig.source.inject_overflow(at(base + 12.5));
    rig.source.inject_sensor_fault(at(base + 14.2), at(base + 14.9));
    rig.source.inject_silent_drop(at(base + 16.4), 30);
    rig.source.inject_saturation(at(base + 17.1), at(base + 17.2));
  }
  rig.clock.oversleep_once(at(38.3), 12'000'000);
  std::uint64_t frames = 0;
  // Built once: constructing a std::function inside the counted region could allocate.
  const std::function<void(const AcquiredFrame&)> consume = [&](const AcquiredFrame&) { ++frames; };
  const std::function<void(const AcquiredFrame&)> ignore;
  rig.run_for(20.0, consume);
  rig.run_for(5.0, ignore, /*drain=*/false);  // a full pool: frames dropped
  rig.drain(consume);

  std::size_t allocations = 0;
  {
    const AllocationCounter counter;
    rig.run_for(5.0, ignore, /*drain=*/false);
    rig.drain(consume);
    rig.run_for(15.0, consume);
    allocations = counter.count();
  }
  const AcquisitionStats s = rig.acquisition.counters().snapshot();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(s.fifo_overflows, 3u);
  EXPECT_EQ(s.silent_gaps, 2u);
  EXPECT_EQ(s.resyncs, 7u);
  EXPECT_GE(s.frames_dropped, 2u);
  EXPECT_GT(frames, 30u);

  // The counter itself works: a malloc the optimiser cannot elide is seen.
  void* (*volatile allocate)(std::size_t) = std::malloc;
  const AllocationCounter probe;
  void* p = allocate(64);
  const std::size_t seen = probe.count();
  std::free(p);
  EXPECT_GE(seen, 1u);
}

// libsoxr: does soxr_process allocate once warmed up? Measured for the variable-rate engine
// (SOXR_VR + soxr_set_io_ratio) and a fixed-ratio stream, at the loop's 2 ms blocks of 3-axis
// 4028 Hz data. Reported, not asserted: the firmware does not use soxr (see the docs).
TEST(AcquisitionAllocation, MeasuresLibsoxr) {
  if (!allocation_counting_available()) GTEST_SKIP() << "sanitizer build";
  const double ratio = 4028.0 / 2048.0;
  for (const bool variable : {true, false}) {
    const soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT64_I, SOXR_FLOAT64_I);
    const soxr_quality_spec_t q = soxr_quality_spec(SOXR_HQ, variable ? SOXR_VR : 0);
    const soxr_runtime_spec_t rt = soxr_runtime_spec(1);
    soxr_error_t error = nullptr;
    soxr_t s = variable ? soxr_create(ratio, 1.0, 3, &error, &io, &q, &rt)
                        : soxr_create(4028.0, 2048.0, 3, &error, &io, &q, &rt);
    ASSERT_EQ(error, nullptr) << error;
    if (variable) soxr_set_io_ratio(s, ratio, 0);
    std::vector<double> in(3 * 16), out(3 * 64);
    std::size_t fed = 0, produced = 0;
    std::int64_t k = 0;
    const auto block = [&](int b) {  // one 2 ms read's worth, with a slow ratio change per second
      const std::size_t n = b % 18 == 0 ? 9 : 8;
      for (std::size_t i = 0; i < n; ++i, ++k) {
        in[3 * i] = std::sin(2.0 * std::numbers::pi * 15.37 * static_cast<double>(k) / 4028.0);
      }
      if (variable && b % 500 == 0)
        soxr_set_io_ratio(s, ratio * (1.0 + 1e-6 * (b / 500 % 3)), 1000);
      std::size_t idone = 0, odone = 0;
      soxr_process(s, in.data(), n, &idone, out.data(), 64, &odone);
      fed += idone;
      produced += odone;
    };
    int b = 0;
    for (; b < 500 * 10; ++b) block(b);  // 10 s warm-up
    std::size_t allocations = 0;
    {
      const AllocationCounter counter;
      for (; b < 500 * 110; ++b) block(b);  // 100 s
      allocations = counter.count();
    }
    std::printf(
        "soxr %s (%s): %zu allocations in soxr_process over 100 s after a 10 s warm-up; "
        "reported delay %.1f output samples, observed %.1f\n",
        variable ? "variable-rate" : "fixed-ratio", soxr_engine(s), allocations, soxr_delay(s),
        static_cast<double>(fed) / ratio - static_cast<double>(produced));
    RecordProperty(variable ? "soxr_vr_allocations" : "soxr_fixed_allocations",
                   std::to_string(allocations));
    soxr_delete(s);
  }
}

}  // namespace
}  // namespace orbitmon::firmware::testing
