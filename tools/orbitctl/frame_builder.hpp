#pragma once
// From a parsed CSV to one-second core::Frames: checks the time column (strictly increasing,
// and regular unless the rate is given), measures the sample rate, and cuts round(fs)-sample
// frames. Every check runs before the first frame is built, so bad timing never yields output.

#include <cstddef>
#include <optional>

#include "csv_reader.hpp"
#include "orbitmon/core/frame.hpp"

namespace orbitctl {

// Each Δt must lie within this fraction of the mean Δt when the rate is measured from t.
inline constexpr double kTimeStepTolerance = 0.01;

struct Timing {
  double sample_rate_hz = 0.0;
  bool measured = false;  // true: from the mean Δt of the t column; false: given by --fs
};

// Throws InputError (file:line:column) on non-increasing t, on irregular t when
// `given_rate_hz` is empty, and when there are too few rows to measure the rate.
[[nodiscard]] Timing determine_timing(const CsvData& data, std::optional<double> given_rate_hz);

struct FramePlan {
  double sample_rate_hz = 0.0;
  std::size_t frame_samples = 0;  // round(fs): one second
  std::size_t frames = 0;         // whole frames in the file
  std::size_t leftover = 0;       // samples of the partial last frame (skipped)
};

// Throws InputError when a frame would be shorter than `min_samples` or longer than
// `max_samples`, or when the file holds less than one frame.
[[nodiscard]] FramePlan plan_frames(const CsvData& data, const Timing& timing,
                                    std::size_t min_samples, std::size_t max_samples);

// Fills `frame` with frame `index` of the plan (reusing its storage); start_time_ns comes from
// the frame's first t, temperature is not available (NaN).
void fill_frame(const CsvData& data, const FramePlan& plan, std::size_t index,
                orbitmon::core::Frame& frame);

}  // namespace orbitctl
