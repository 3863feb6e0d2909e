// Captures through the real ProcessingThread: requested by the main thread, run between frames
// on the processing thread, progress published through the snapshot; cancel; and the
// processing path stays allocation-free while a capture runs (commissioning_allocation_test).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "commissioning_bench.hpp"
#include "orbitmon/firmware/frame_pool.hpp"
#include "pool_only_backend.hpp"
#include "service/processing_thread.hpp"

namespace orbitmon::firmware::testing {
namespace {

using namespace std::chrono_literals;

class CaptureThread : public ::testing::Test {
 protected:
  FramePool pool{4, kFrameSamples};
  PoolOnlyBackend backend;
  Snapshot<modbus_map::PublishedFeatures> snapshot;
  std::mt19937_64 rng{7};
  std::uint64_t sequence = 0;
  Eigen::Vector3d gravity{0.3, -9.7, 1.4};  // housing axes, |g| = 9.81

  DeviceState calibrated() const {
    DeviceState s;
    CalibrationRecord c;
    c.model = core::CalibrationParams{};
    s.calibration = c;
    return s;
  }

  // Publishes one frame and waits (bounded) until the thread processed it.
  void process_one(ProcessingThread& t) {
    const std::uint64_t before = t.frames_processed();
    ASSERT_TRUE(pool.publish(frame_of(still_samples(gravity, 0.05, rng), ++sequence)));
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (t.frames_processed() == before && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_GT(t.frames_processed(), before) << "processing thread did not take the frame";
  }
};

TEST_F(CaptureThread, ACaptureRunsBetweenFramesAndPublishesItsProgress) {
  ProcessingThread thread(pool, backend, snapshot, calibrated(), core::Thresholds{}, nullptr,
                          std::nullopt);
  thread.start();
  EXPECT_EQ(thread.capture_progress().id, 0u);
  CaptureSpec spec;
  spec.kind = CaptureKind::assembly;
  spec.frames = 3;
  thread.request_capture(spec, 7);
  for (std::uint32_t i = 1; i <= 3; ++i) {
    process_one(thread);
    const CaptureProgress p = thread.capture_progress();
    EXPECT_EQ(p.id, 7u);
    EXPECT_EQ(p.frames_valid, i);
  }
  const CaptureProgress p = thread.capture_progress();
  ASSERT_EQ(p.outcome, CaptureOutcome::complete);
  EXPECT_EQ(p.samples, 3.0 * kFrameSamples);
  // Mean of 6144 samples of σ 0.05: 6.4e-4 per axis; 5σ.
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p.mean[static_cast<std::size_t>(a)], gravity[a], 3.2e-3);
  // Finished: later frames leave it as it is.
  process_one(thread);
  EXPECT_EQ(thread.capture_progress().frames_seen, 3u);
  thread.stop_after_drain();
}

TEST_F(CaptureThread, CancelStopsTheCapture) {
  ProcessingThread thread(pool, backend, snapshot, calibrated(), core::Thresholds{}, nullptr,
                          std::nullopt);
  thread.start();
  CaptureSpec spec;
  spec.kind = CaptureKind::position;
  spec.frames = 3;
  thread.request_capture(spec, 9);
  process_one(thread);
  thread.request_capture_cancel();
  for (int i = 0; i < 3; ++i) process_one(thread);
  const CaptureProgress p = thread.capture_progress();
  EXPECT_EQ(p.id, 9u);
  EXPECT_EQ(p.frames_seen, 1u);
  EXPECT_FALSE(p.finished());
  thread.stop_after_drain();
}

}  // namespace
}  // namespace orbitmon::firmware::testing
