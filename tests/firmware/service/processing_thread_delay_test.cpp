// How late the ProcessingThread publishes each result, on the backend's clock: a result
// published more than half a frame after its frame ended counts in frames_published_late (the
// register a PLC programmer reads to know that polling twice a frame saw every value).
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
constexpr std::int64_t kMs = 1'000'000;

class PublicationDelay : public ::testing::Test {
 protected:
  FramePool pool{4, kFrameSamples};
  Snapshot<modbus_map::PublishedFeatures> snapshot;
  std::mt19937_64 rng{11};
  std::uint64_t sequence = 0;

  // Frame `sequence` spans [sequence, sequence + 1) s (frame_of); the clock stands `delay_ms`
  // after its end while the thread processes it.
  void process_one(ProcessingThread& t, PoolOnlyBackend& backend, std::int64_t delay_ms) {
    ++sequence;
    backend.set_clock().set(static_cast<std::int64_t>(sequence + 1) * 1000 * kMs + delay_ms * kMs);
    const std::uint64_t before = t.frames_processed();
    ASSERT_TRUE(pool.publish(frame_of(still_samples({0.0, 0.0, 9.81}, 0.05, rng), sequence)));
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (t.frames_processed() == before && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_GT(t.frames_processed(), before) << "processing thread did not take the frame";
  }
};

TEST_F(PublicationDelay, ResultsPublishedMoreThanHalfAFrameLateAreCounted) {
  PoolOnlyBackend backend;
  ProcessingThread thread(pool, backend, snapshot, DeviceState{}, core::Thresholds{}, nullptr,
                          std::nullopt);
  thread.start();
  process_one(thread, backend, 30);   // the usual: 23 ms resampler delay + wake-ups, processing
  process_one(thread, backend, 500);  // exactly half a frame: the value still stays half a frame
  EXPECT_EQ(thread.frames_published_late(), 0u);
  EXPECT_EQ(thread.max_publication_delay_ns(), 500 * kMs);
  process_one(thread, backend, 501);
  EXPECT_EQ(thread.frames_published_late(), 1u);
  process_one(thread, backend, 2500);  // far behind: still one frame, counted once
  process_one(thread, backend, 10);
  EXPECT_EQ(thread.frames_published_late(), 2u);
  EXPECT_EQ(thread.max_publication_delay_ns(), 2500 * kMs);
  thread.stop_after_drain();
}

TEST_F(PublicationDelay, VirtualTimeWithoutPaceCountsNothing) {
  PoolOnlyBackend backend(/*wall_paced=*/false);
  ProcessingThread thread(pool, backend, snapshot, DeviceState{}, core::Thresholds{}, nullptr,
                          std::nullopt);
  thread.start();
  process_one(thread, backend, 3000);  // time ran ahead of processing, as it may there
  EXPECT_EQ(thread.frames_published_late(), 0u);
  EXPECT_EQ(thread.max_publication_delay_ns(), 0);
  thread.stop_after_drain();
}

}  // namespace
}  // namespace orbitmon::firmware::testing
