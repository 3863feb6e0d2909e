#pragma once
// What acquisition hands to the processing thread: one frame of exactly 2048 Hz samples on the
// monotonic time line, with the conditions under which it was acquired (docs/acquisition.md).

#include <cstdint>

#include "orbitmon/core/frame.hpp"

namespace orbitmon::firmware {

// Quality flags of a frame (bit mask). Each names the frame in which the event happened.
namespace frame_flags {
// The FIFO overflowed: chip samples were lost and the gap they left lies in this frame.
inline constexpr std::uint16_t overflow = 1u << 0;
// The driver lost FIFO record framing (reset, data discarded); the gap lies in this frame.
inline constexpr std::uint16_t misaligned = 1u << 1;
// The time base was re-established in this frame after a gap (any cause, including samples
// missing without a driver flag, found from the sample count against the clock).
inline constexpr std::uint16_t resync = 1u << 2;
// A chip sample contributing to this frame sat at ±16 g full scale.
inline constexpr std::uint16_t saturated = 1u << 3;
// The chip was not answering or not configured for part of this frame.
inline constexpr std::uint16_t sensor_fault = 1u << 4;
// The chip's sample rate was still being measured: the time base is not yet trusted.
inline constexpr std::uint16_t rate_not_settled = 1u << 5;
// Some samples could not be computed (no chip data around them); they hold NaN.
inline constexpr std::uint16_t samples_missing = 1u << 6;
}  // namespace frame_flags

struct AcquiredFrame {
  // samples: 3 × 2048, m/s² (raw counts × 9.80665/2048, uncalibrated); sample_rate_hz: the best
  // estimate of the true output rate (2048 Hz once settled); start_time_ns: monotonic time of
  // sample 0; temperature_c: mean chip temperature of the chip samples behind the frame.
  core::Frame frame;
  std::uint64_t sequence = 0;         // counts every frame assembled, so a gap means frames dropped
  std::uint16_t flags = 0;            // frame_flags
  std::uint32_t missing_samples = 0;  // NaN samples (see frame_flags::samples_missing)
  double chip_rate_hz = core::kNaN;   // measured accelerometer rate of the chip when cut
  double chip_rate_rel_std = core::kNaN;  // its relative standard error

  [[nodiscard]] bool has(std::uint16_t flag) const noexcept { return (flags & flag) != 0; }
};

// Copies without allocating when `to` already holds a frame of the same size.
inline void copy_frame(const AcquiredFrame& from, AcquiredFrame& to) noexcept {
  to.frame.samples.noalias() = from.frame.samples;
  to.frame.sample_rate_hz = from.frame.sample_rate_hz;
  to.frame.start_time_ns = from.frame.start_time_ns;
  to.frame.temperature_c = from.frame.temperature_c;
  to.sequence = from.sequence;
  to.flags = from.flags;
  to.missing_samples = from.missing_samples;
  to.chip_rate_hz = from.chip_rate_hz;
  to.chip_rate_rel_std = from.chip_rate_rel_std;
}

}  // namespace orbitmon::firmware
