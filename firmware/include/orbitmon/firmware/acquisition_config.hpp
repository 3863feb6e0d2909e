#pragma once
// Settings of the acquisition thread, with their defaults and why (docs/acquisition.md).

#include <cstddef>
#include <cstdint>

namespace orbitmon::firmware {

// Frames are resampled to exactly this rate on the monotonic time line.
inline constexpr double kOutputRateHz = 2048.0;

struct AcquisitionConfig {
  // Wake-up period of the loop. The FIFO holds ~10 ms of 4 kHz samples, so 2 ms leaves four
  // periods of slack before an overflow.
  std::int64_t period_ns = 2'000'000;
  // Samples the loop can take per read: well above the FIFO's 42 distinct samples, so a read
  // never leaves samples behind (a read that fills it is not used for rate estimation).
  std::size_t read_buffer_samples = 512;
  // Samples per frame: 1 s at 2048 Hz.
  std::size_t frame_samples = 2048;

  // Chip-rate estimation: least-squares slope over this much recent data, 'settled' once it
  // spans settle_span_s and its relative standard error is below settled_rel_std (10× under
  // the 2·10⁻⁵ frequency budget).
  double rate_window_s = 20.0;
  double rate_settle_span_s = 10.0;
  double rate_settled_rel_std = 2e-6;
  // A read whose sample count is this far from the count the clock predicts is taken as a
  // silent gap (samples lost or repeated without a driver flag) and the time base is re-synced.
  // 1 ms is 4 samples, far outside the ~100 µs read-time jitter.
  double resync_threshold_s = 1e-3;

  // Anti-alias filter (Kaiser-windowed sinc at the chip rate): flat to passband_hz, at least
  // stopband_db down from stopband_hz, which stays below the 1024 Hz output Nyquist even at +1 %
  // chip clock error, so nothing aliases.
  double passband_hz = 850.0;
  double stopband_hz = 1000.0;
  double stopband_db = 90.0;

  // SCHED_FIFO at this priority and mlockall, when permitted (else a warning, normal scheduling).
  bool realtime = true;
  int realtime_priority = 80;
};

}  // namespace orbitmon::firmware
