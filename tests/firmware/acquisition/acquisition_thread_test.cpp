// The thread API: start/stop on virtual time with a consumer on another thread, and the
// real-time request on the real monotonic clock (granted or reported, never fatal).
#include <gtest/gtest.h>
#include <sys/mman.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "acquisition_rig.hpp"

namespace orbitmon::firmware::testing {
namespace {

TEST(AcquisitionThread, StartsStopsAndHandsFramesToAnotherThread) {
  const FakeChip chip;
  Rig rig(chip);
  const RealtimeStatus status = rig.acquisition.start();
  EXPECT_TRUE(status.warning.empty());  // real time not requested on virtual time
  EXPECT_TRUE(rig.acquisition.running());
  EXPECT_THROW(rig.acquisition.start(), std::logic_error);
  EXPECT_THROW(rig.acquisition.run_inline(1), std::logic_error);
  // This thread is the consumer; the loop runs virtual time as fast as it can.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::uint64_t received = 0, last = 0;
  bool ordered = true;
  while (received < 5 && std::chrono::steady_clock::now() < deadline) {
    if (const AcquiredFrame* f = rig.pool.pop()) {
      if (received > 0 && f->sequence <= last) ordered = false;
      last = f->sequence;
      ++received;
      rig.pool.release(f);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  rig.acquisition.stop();
  rig.acquisition.stop();  // idempotent
  EXPECT_FALSE(rig.acquisition.running());
  EXPECT_EQ(received, 5u);
  EXPECT_TRUE(ordered);
  const AcquisitionStats s = rig.acquisition.counters().snapshot();
  EXPECT_EQ(s.frames_completed, s.frames_published + s.frames_dropped);
  EXPECT_GT(s.wakeups, 2000u);
  // Stopped means stopped: the counters no longer move, and inline running works again.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(rig.acquisition.counters().wakeups.get(), s.wakeups);
  rig.acquisition.run_inline(10);
  EXPECT_EQ(rig.acquisition.counters().wakeups.get(), s.wakeups + 10);
}

TEST(AcquisitionThread, RequestsRealTimeAndReportsWhatItGot) {
  MonotonicClock clock;
  FakeChip chip;
  chip.start_ns = clock.now_ns();
  chip.read_jitter_ns = 0.0;  // the real clock brings its own
  FakeAccelSource source(clock, chip);
  FramePool pool(4, 2048);
  AcquisitionConfig config;  // realtime = true
  AcquisitionThread acquisition(source, clock, pool, config);
  const RealtimeStatus status = acquisition.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  acquisition.stop();
  if (status.memory_locked) munlockall();  // leave the test process as it was
  // Either everything was granted, or the caller has a message to log.
  EXPECT_EQ(status.fifo_scheduling && status.memory_locked, status.warning.empty());
  std::printf("SCHED_FIFO %s, mlockall %s%s%s\n", status.fifo_scheduling ? "granted" : "refused",
              status.memory_locked ? "granted" : "refused", status.warning.empty() ? "" : ": ",
              status.warning.c_str());
  const AcquisitionStats s = acquisition.counters().snapshot();
  EXPECT_GT(s.wakeups, 20u);  // ~50 wake-ups of 2 ms in 100 ms
  EXPECT_LT(s.wakeups, 80u);  // absolute-time sleeps, not a spin
  EXPECT_GT(s.input_samples, 200u);
}

}  // namespace
}  // namespace orbitmon::firmware::testing
