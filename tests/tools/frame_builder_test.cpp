// Time-column checks, rate measurement and one-second framing.

#include "frame_builder.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <utility>

#include "input_error.hpp"
#include "input_error_of.hpp"

namespace orbitctl {
namespace {

// `rows` samples at `fs` with t = k/fs written with 9 decimals; `t_of` may perturb t.
CsvData make_data(std::size_t rows, double fs,
                  const std::function<double(std::size_t, double)>& t_of = {}) {
  std::ostringstream text;
  text << "t,ax,ay,az\n";
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) / fs;
    char line[96];
    std::snprintf(line, sizeof line, "%.9f,%zu,%zu,%zu\n", t_of ? t_of(k, t) : t, k, k + 1, k + 2);
    text << line;
  }
  std::istringstream in(text.str());
  return parse_csv(in, "data.csv");
}

template <typename F>
std::string error_of(F&& f) {
  return testing::input_error_of(std::forward<F>(f));
}

TEST(OrbitctlFrameBuilder, MeasuresTheRateFromTheMeanSpacing) {
  const CsvData d = make_data(5120, 2048.0);
  const Timing t = determine_timing(d, std::nullopt);
  EXPECT_TRUE(t.measured);
  EXPECT_NEAR(t.sample_rate_hz, 2048.0, 2048.0 * 1e-6);
}

TEST(OrbitctlFrameBuilder, AcceptsJitterWithinTheTolerance) {
  // ±0.5 % of a step on every other sample.
  const CsvData d = make_data(401, 1000.0, [](std::size_t k, double t) {  // last row unshifted
    return t + ((k % 2 == 1) ? 0.005e-3 : 0.0);
  });
  EXPECT_NEAR(determine_timing(d, std::nullopt).sample_rate_hz, 1000.0, 1e-3);
}

TEST(OrbitctlFrameBuilder, RejectsNonIncreasingTimeWithItsLine) {
  const CsvData back = make_data(100, 1000.0, [](std::size_t k, double t) {
    return k == 40 ? t - 0.002 : t;  // row 40 is line 42
  });
  const std::string msg = error_of([&] { (void)determine_timing(back, std::nullopt); });
  EXPECT_EQ(msg.rfind("data.csv:42:1: t = 0.038 s is not greater than t = 0.039 s on line 41", 0),
            0u)
      << msg;
  EXPECT_NE(msg.find("strictly increasing"), std::string::npos) << msg;

  const CsvData repeat = make_data(100, 1000.0, [](std::size_t k, double t) {
    return k == 10 ? 0.009 : t;  // same as row 9
  });
  EXPECT_EQ(
      error_of([&] { (void)determine_timing(repeat, std::nullopt); }).rfind("data.csv:12:1: ", 0),
      0u);
}

TEST(OrbitctlFrameBuilder, MonotonicityIsCheckedEvenWithAGivenRate) {
  const CsvData back =
      make_data(100, 1000.0, [](std::size_t k, double t) { return k == 40 ? t - 0.002 : t; });
  EXPECT_EQ(error_of([&] { (void)determine_timing(back, 1000.0); }).rfind("data.csv:42:1: ", 0),
            0u);
}

TEST(OrbitctlFrameBuilder, RejectsIrregularTimeWithItsLine) {
  // One dropped sample: from row 30 on, t is one step late.
  const CsvData gap =
      make_data(300, 1000.0, [](std::size_t k, double t) { return k >= 30 ? t + 1e-3 : t; });
  const std::string msg = error_of([&] { (void)determine_timing(gap, std::nullopt); });
  EXPECT_EQ(msg.rfind("data.csv:32:1: irregular sampling: the time step 0.002 s from line 31", 0),
            0u)
      << msg;
  EXPECT_NE(msg.find("differs by 100 % from the typical step 0.001 s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("every step must be within 1 % of the mean step"), std::string::npos) << msg;
}

TEST(OrbitctlFrameBuilder, ALargeGapIsReportedWhereItIsNotWhereTheMeanIsOff) {
  // 50 steps missing at row 30: the mean step is 1.2 ms, every 1 ms step is 17 % off it.
  const CsvData gap =
      make_data(300, 1000.0, [](std::size_t k, double t) { return k >= 30 ? t + 0.05 : t; });
  const std::string msg = error_of([&] { (void)determine_timing(gap, std::nullopt); });
  EXPECT_EQ(msg.rfind("data.csv:32:1: irregular sampling: the time step 0.051 s from line 31", 0),
            0u)
      << msg;
}

TEST(OrbitctlFrameBuilder, AGivenRateSkipsTheRegularityCheck) {
  const CsvData gap =
      make_data(300, 1000.0, [](std::size_t k, double t) { return k >= 30 ? t + 1e-3 : t; });
  const Timing t = determine_timing(gap, 1000.0);
  EXPECT_FALSE(t.measured);
  EXPECT_EQ(t.sample_rate_hz, 1000.0);
}

TEST(OrbitctlFrameBuilder, NeedsRowsToMeasureTheRate) {
  std::istringstream none("t,ax,ay,az\n");
  const CsvData empty = parse_csv(none, "data.csv");
  EXPECT_EQ(error_of([&] { (void)determine_timing(empty, std::nullopt); }),
            "data.csv: no data rows after the header, fewer samples than one frame");
  const CsvData one = make_data(1, 1000.0);
  EXPECT_NE(error_of([&] { (void)determine_timing(one, std::nullopt); }).find("only one data row"),
            std::string::npos);
}

TEST(OrbitctlFrameBuilder, CutsOneSecondFramesAndReportsTheRemainder) {
  const CsvData d = make_data(5120, 2048.0);
  const FramePlan plan = plan_frames(d, determine_timing(d, std::nullopt), 64, 8192);
  EXPECT_EQ(plan.frame_samples, 2048u);
  EXPECT_EQ(plan.frames, 2u);
  EXPECT_EQ(plan.leftover, 1024u);

  orbitmon::core::Frame frame;
  fill_frame(d, plan, 1, frame);
  ASSERT_EQ(frame.size(), 2048);
  EXPECT_EQ(frame.start_time_ns, 1'000'000'000);
  EXPECT_NEAR(frame.sample_rate_hz, 2048.0, 1e-3);
  EXPECT_EQ(frame.samples(0, 0), 2048.0);
  EXPECT_EQ(frame.samples(1, 0), 2049.0);
  EXPECT_EQ(frame.samples(2, 2047), 4097.0);
}

TEST(OrbitctlFrameBuilder, FrameLengthIsTheRoundedRate) {
  const CsvData d = make_data(3000, 1000.4);
  const FramePlan plan = plan_frames(d, determine_timing(d, 1000.6), 64, 8192);
  EXPECT_EQ(plan.frame_samples, 1001u);
  EXPECT_EQ(plan.frames, 2u);
  EXPECT_EQ(plan.leftover, 998u);
  EXPECT_EQ(plan.sample_rate_hz, 1000.6);
}

TEST(OrbitctlFrameBuilder, RejectsLessThanOneFrame) {
  const CsvData d = make_data(100, 2048.0);
  const std::string msg =
      error_of([&] { (void)plan_frames(d, determine_timing(d, std::nullopt), 64, 8192); });
  EXPECT_EQ(msg.rfind("data.csv: 100 samples (lines 2-101) are fewer than one frame of 2048 "
                      "samples",
                      0),
            0u)
      << msg;
}

TEST(OrbitctlFrameBuilder, RejectsFramesTooShortOrTooLongForTheAnalysis) {
  const CsvData ms = make_data(200, 1.0);  // t in seconds is really t in ms, say
  const std::string short_msg =
      error_of([&] { (void)plan_frames(ms, determine_timing(ms, std::nullopt), 64, 8192); });
  EXPECT_NE(short_msg.find("fewer than the 64 the analysis needs"), std::string::npos) << short_msg;

  const CsvData fast = make_data(100, 1000.0);
  const std::string long_msg = error_of([&] {
    (void)plan_frames(fast, Timing{10000.0, false}, 64, 8192);
  });
  EXPECT_NE(long_msg.find("more than max_samples = 8192"), std::string::npos) << long_msg;
}

}  // namespace
}  // namespace orbitctl
