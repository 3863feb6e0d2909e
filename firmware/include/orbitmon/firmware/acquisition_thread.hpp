#pragma once
// The real-time acquisition thread (DESIGN.md §6, docs/acquisition.md): wakes on an absolute-time
// timer every period, drains the AccelSource, resamples to exactly 2048 Hz on the monotonic time
// line, cuts 1 s frames and publishes them into a FramePool. The loop never allocates, locks,
// logs or throws; it counts instead (AcquisitionCounters).

#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <thread>

#include "orbitmon/firmware/accel_source.hpp"
#include "orbitmon/firmware/acquisition_config.hpp"
#include "orbitmon/firmware/acquisition_counters.hpp"
#include "orbitmon/firmware/clock.hpp"
#include "orbitmon/firmware/frame_pool.hpp"

namespace orbitmon::firmware {

// What start() obtained. The caller logs `warning` (the thread never logs).
struct RealtimeStatus {
  bool fifo_scheduling = false;  // SCHED_FIFO granted
  bool memory_locked = false;    // mlockall(MCL_CURRENT | MCL_FUTURE) granted
  std::string warning;           // empty when everything requested was granted
};

class AcquisitionLoop;

class AcquisitionThread {
 public:
  // All buffers are allocated here. Throws std::invalid_argument on a bad configuration (named
  // in the message) or a pool whose frame size differs from config.frame_samples. `source`,
  // `clock` and `pool` must outlive this object.
  AcquisitionThread(AccelSource& source, Clock& clock, FramePool& pool,
                    const AcquisitionConfig& config = {});
  ~AcquisitionThread();  // stops the thread
  AcquisitionThread(const AcquisitionThread&) = delete;
  AcquisitionThread& operator=(const AcquisitionThread&) = delete;

  // Starts the loop on a new thread: mlockall and SCHED_FIFO when config.realtime and permitted,
  // otherwise normal scheduling and a warning. Throws std::logic_error if already running and
  // std::system_error if no thread can be created.
  RealtimeStatus start();
  // Asks the loop to finish its current iteration and joins it (returns within about one
  // period). Idempotent. Memory stays locked.
  void stop() noexcept;
  [[nodiscard]] bool running() const noexcept { return thread_.joinable(); }

  // Runs `iterations` loop iterations on the calling thread instead (simulation, tests,
  // benchmarks): the same code as the thread. Not while running().
  void run_inline(std::size_t iterations);

  [[nodiscard]] const AcquisitionCounters& counters() const noexcept { return counters_; }
  // How long after its time stamp an output sample is computed (half the anti-alias filter
  // plus a jitter margin, ~23 ms at 4 kHz); frames are complete this long after their end.
  [[nodiscard]] std::int64_t output_delay_ns() const noexcept;

 private:
  void thread_main() noexcept;

  AcquisitionConfig config_;
  AcquisitionCounters counters_;
  std::unique_ptr<AcquisitionLoop> loop_;
  std::atomic<bool> stop_requested_{false};
  std::thread thread_;
};

}  // namespace orbitmon::firmware
