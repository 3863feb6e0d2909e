#pragma once
// The acquisition thread's code on virtual time: a fake chip, a manual clock, a frame pool and
// the loop run inline, with completed frames handed to the test as they are popped.

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

#include "fake_accel_source.hpp"
#include "manual_clock.hpp"
#include "orbitmon/core/sine_fit.hpp"
#include "orbitmon/firmware/acquisition_thread.hpp"
#include "orbitmon/firmware/frame_pool.hpp"

namespace orbitmon::firmware::testing {

inline AcquisitionConfig virtual_time_config() {
  AcquisitionConfig c;
  c.realtime = false;  // a loop on virtual time never sleeps: never give it SCHED_FIFO
  return c;
}

struct Rig {
  explicit Rig(const FakeChip& chip, const AcquisitionConfig& config = virtual_time_config(),
               std::size_t pool_frames = 8)
      : clock(chip.start_ns - 3'000'000),
        source(clock, chip),
        pool(pool_frames, static_cast<Eigen::Index>(config.frame_samples)),
        acquisition(source, clock, pool, config) {}

  // Runs until virtual time `seconds` from now, passing every frame popped to `on_frame` (if
  // set) and releasing it. With `drain` false frames pile up in the pool.
  void run_for(double seconds, const std::function<void(const AcquiredFrame&)>& on_frame = {},
               bool drain = true) {
    const std::int64_t end = clock.now_ns() + static_cast<std::int64_t>(seconds * 1e9);
    for (std::size_t i = 1; clock.now_ns() < end; ++i) {
      acquisition.run_inline(1);
      if (drain && i % 64 == 0) this->drain(on_frame);  // 128 ms: at most one frame per pass
    }
    if (drain) this->drain(on_frame);
  }
  void drain(const std::function<void(const AcquiredFrame&)>& on_frame = {}) {
    while (const AcquiredFrame* f = pool.pop()) {
      if (on_frame) on_frame(*f);
      pool.release(f);
    }
  }

  ManualClock clock;
  FakeAccelSource source;
  FramePool pool;
  AcquisitionThread acquisition;
};

// The frame's timing error against the chip's truth, from the phase of the fitted sine on
// `axis`: positive when the samples show the signal later than their time stamps say.
inline double timing_error_s(const AcquiredFrame& f, const core::SineFit& fit, int axis,
                             const FakeChip& chip) {
  const double n = static_cast<double>(f.frame.size());
  const double centre_s =
      1e-9 * static_cast<double>(f.frame.start_time_ns) + 0.5 * (n - 1.0) / f.frame.sample_rate_hz;
  const double w = 2.0 * std::numbers::pi * chip.frequency_hz;
  // truth: A sin(w t + φ) = A cos(w t + φ − π/2); fit: A cos(ω t' + phase) with t' centred.
  const double expected =
      w * centre_s + chip.phase_rad[static_cast<std::size_t>(axis)] - 0.5 * std::numbers::pi;
  const double d = std::remainder(fit.axis[static_cast<std::size_t>(axis)].phase_rad - expected,
                                  2.0 * std::numbers::pi);
  return d / w;
}

}  // namespace orbitmon::firmware::testing
