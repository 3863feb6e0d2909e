// The frame pool: frames travel by index without allocation; an exhausted pool drops the newest
// frame and counts it, never blocking the producer.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "orbitmon/firmware/frame_pool.hpp"

namespace orbitmon::firmware {
namespace {

AcquiredFrame frame_with(std::uint64_t sequence, Eigen::Index samples) {
  AcquiredFrame f;
  f.frame.samples = core::Samples::Constant(core::kAxes, samples, static_cast<double>(sequence));
  f.frame.start_time_ns = static_cast<std::int64_t>(sequence) * 1'000'000'000;
  f.sequence = sequence;
  f.flags = frame_flags::resync;
  return f;
}

TEST(FramePool, DeliversCopiesInOrder) {
  FramePool pool(4, 16);
  for (std::uint64_t s = 0; s < 3; ++s) EXPECT_TRUE(pool.publish(frame_with(s, 16)));
  for (std::uint64_t s = 0; s < 3; ++s) {
    const AcquiredFrame* f = pool.pop();
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->sequence, s);
    EXPECT_EQ(f->frame.samples(2, 15), static_cast<double>(s));
    EXPECT_EQ(f->frame.start_time_ns, static_cast<std::int64_t>(s) * 1'000'000'000);
    EXPECT_TRUE(f->has(frame_flags::resync));
    pool.release(f);
  }
  EXPECT_EQ(pool.pop(), nullptr);
}

TEST(FramePool, ExhaustionDropsTheNewestFrameAndCountsIt) {
  FramePool pool(4, 16);
  for (std::uint64_t s = 0; s < 7; ++s) pool.publish(frame_with(s, 16));
  EXPECT_EQ(pool.published(), 4u);
  EXPECT_EQ(pool.dropped(), 3u);
  // The oldest frames survive; released frames are reusable.
  const AcquiredFrame* first = pool.pop();
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->sequence, 0u);
  pool.release(first);
  EXPECT_TRUE(pool.publish(frame_with(7, 16)));
  std::uint64_t expect[] = {1, 2, 3, 7};
  for (const std::uint64_t s : expect) {
    const AcquiredFrame* f = pool.pop();
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->sequence, s);
    pool.release(f);
  }
}

TEST(FramePool, RefusesFramesOfTheWrongSize) {
  FramePool pool(2, 16);
  EXPECT_FALSE(pool.publish(frame_with(0, 8)));
  EXPECT_EQ(pool.dropped(), 1u);
}

TEST(FramePool, ProducerAndConsumerThreadsAccountForEveryFrame) {
  constexpr std::uint64_t kFrames = 20000;
  FramePool pool(4, 64);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::atomic<bool> done{false};
  std::uint64_t received = 0, out_of_order = 0, corrupt = 0, last = 0;
  std::thread consumer([&] {
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);  // read before popping
      const AcquiredFrame* f = pool.pop();
      if (f == nullptr) {
        if (finished || std::chrono::steady_clock::now() > deadline) break;
        continue;
      }
      if (received > 0 && f->sequence <= last) ++out_of_order;
      if (f->frame.samples(0, 0) != static_cast<double>(f->sequence) ||
          f->frame.samples(2, 63) != static_cast<double>(f->sequence)) {
        ++corrupt;
      }
      last = f->sequence;
      ++received;
      pool.release(f);
    }
  });
  AcquiredFrame scratch = frame_with(0, 64);
  for (std::uint64_t s = 0; s < kFrames; ++s) {
    scratch.sequence = s;
    scratch.frame.samples.setConstant(static_cast<double>(s));
    pool.publish(scratch);  // never blocks
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_EQ(pool.published() + pool.dropped(), kFrames);
  EXPECT_EQ(received, pool.published());
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(corrupt, 0u);
}

}  // namespace
}  // namespace orbitmon::firmware
