#include "frame_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "input_error.hpp"
#include "text_number.hpp"

namespace orbitctl {

namespace {

// A fraction as a percentage without an exponent: "0.5", "50", "1300".
std::string percent(double fraction) {
  const double p = 100.0 * fraction;
  return p >= 100.0 ? format_significant(std::round(p), 15) : format_significant(p, 3);
}

// int64 nanoseconds hold about ±292 years.
constexpr double kMaxAbsTimeS = 9.0e9;

}  // namespace

Timing determine_timing(const CsvData& data, std::optional<double> given_rate_hz) {
  const std::size_t n = data.rows();
  if (n == 0) {
    throw file_error(data.source, "no data rows after the header, fewer samples than one frame");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(data.t_s[i]) > kMaxAbsTimeS) {
      throw located_error(data.source, CsvData::line_of_row(i), 1,
                          "t = " + format_exact(data.t_s[i]) +
                              " s is too large to be a timestamp in seconds (limit ±9e9 s)");
    }
    if (i > 0 && !(data.t_s[i] > data.t_s[i - 1])) {
      throw located_error(data.source, CsvData::line_of_row(i), 1,
                          "t = " + format_exact(data.t_s[i]) +
                              " s is not greater than t = " + format_exact(data.t_s[i - 1]) +
                              " s on line " + std::to_string(CsvData::line_of_row(i - 1)) +
                              "; t must be strictly increasing");
    }
  }
  if (given_rate_hz) return Timing{*given_rate_hz, false};

  if (n < 2) {
    throw file_error(data.source,
                     "only one data row: the sample rate cannot be measured from t, and one "
                     "sample is fewer than one frame");
  }
  // The rule: every step within the tolerance of the mean step.
  const double mean_step = (data.t_s[n - 1] - data.t_s[0]) / static_cast<double>(n - 1);
  const auto off = [&](std::size_t i, double reference) {
    return std::abs((data.t_s[i] - data.t_s[i - 1]) - reference) > kTimeStepTolerance * reference;
  };
  std::size_t bad = 0;
  for (std::size_t i = 1; i < n && bad == 0; ++i) {
    if (off(i, mean_step)) bad = i;
  }
  if (bad != 0) {
    // A large gap drags the mean away from every ordinary step; point at the row that is off
    // from the typical (median) step instead, when there is one.
    std::vector<double> steps(n - 1);
    for (std::size_t i = 1; i < n; ++i) steps[i - 1] = data.t_s[i] - data.t_s[i - 1];
    const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
    std::nth_element(steps.begin(), middle, steps.end());
    const double typical = *middle;
    for (std::size_t i = 1; i < n; ++i) {
      if (off(i, typical)) {
        bad = i;
        break;
      }
    }
    const double step = data.t_s[bad] - data.t_s[bad - 1];
    throw located_error(data.source, CsvData::line_of_row(bad), 1,
                        "irregular sampling: the time step " + format_significant(step) +
                            " s from line " + std::to_string(CsvData::line_of_row(bad - 1)) +
                            " differs by " + percent(std::abs(step - typical) / typical) +
                            " % from the typical step " + format_significant(typical) +
                            " s; every step must be within " + percent(kTimeStepTolerance) +
                            " % of the mean step " + format_significant(mean_step) +
                            " s (fix t, or give the rate with --fs)");
  }
  return Timing{1.0 / mean_step, true};
}

FramePlan plan_frames(const CsvData& data, const Timing& timing, std::size_t min_samples,
                      std::size_t max_samples) {
  FramePlan plan;
  plan.sample_rate_hz = timing.sample_rate_hz;
  const std::string rate = format_significant(timing.sample_rate_hz, 9) + " Hz" +
                           (timing.measured ? " measured from t" : " given by --fs");
  const double rounded = std::round(timing.sample_rate_hz);
  if (rounded < static_cast<double>(min_samples)) {
    throw file_error(data.source, "the sample rate " + rate + " gives frames of " +
                                      format_significant(rounded, 12) +
                                      " samples, fewer than the " + std::to_string(min_samples) +
                                      " the analysis needs (is t in seconds?)");
  }
  if (rounded > static_cast<double>(max_samples)) {
    throw file_error(data.source,
                     "the sample rate " + rate + " gives frames of " +
                         format_significant(rounded, 12) +
                         " samples, more than max_samples = " + std::to_string(max_samples) +
                         " (raise it with --config, or check that t is in seconds)");
  }
  plan.frame_samples = static_cast<std::size_t>(rounded);
  plan.frames = data.rows() / plan.frame_samples;
  plan.leftover = data.rows() % plan.frame_samples;
  if (plan.frames == 0) {
    throw file_error(data.source, std::to_string(data.rows()) + " samples (lines 2-" +
                                      std::to_string(CsvData::line_of_row(data.rows() - 1)) +
                                      ") are fewer than one frame of " +
                                      std::to_string(plan.frame_samples) +
                                      " samples (one second at " + rate + ")");
  }
  return plan;
}

void fill_frame(const CsvData& data, const FramePlan& plan, std::size_t index,
                orbitmon::core::Frame& frame) {
  const std::size_t first = index * plan.frame_samples;
  const auto cols = static_cast<Eigen::Index>(plan.frame_samples);
  frame.samples.resize(orbitmon::core::kAxes, cols);
  for (int axis = 0; axis < orbitmon::core::kAxes; ++axis) {
    const double* src = data.acc[static_cast<std::size_t>(axis)].data() + first;
    for (Eigen::Index k = 0; k < cols; ++k) frame.samples(axis, k) = src[k];
  }
  frame.sample_rate_hz = plan.sample_rate_hz;
  frame.start_time_ns = std::llround(data.t_s[first] * 1e9);
  frame.temperature_c = orbitmon::core::kNaN;
}

}  // namespace orbitctl
