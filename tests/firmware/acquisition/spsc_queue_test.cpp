// The lock-free SPSC ring: capacity rules, order, full/empty, and two threads hammering it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>

#include "orbitmon/firmware/spsc_queue.hpp"

namespace orbitmon::firmware {
namespace {

TEST(SpscQueue, CapacityMustBeAPowerOfTwo) {
  EXPECT_THROW(SpscQueue<int>(0), std::invalid_argument);
  EXPECT_THROW(SpscQueue<int>(1), std::invalid_argument);
  EXPECT_THROW(SpscQueue<int>(6), std::invalid_argument);
  EXPECT_EQ(SpscQueue<int>(8).capacity(), 8u);
}

TEST(SpscQueue, KeepsOrderAndRefusesWhenFullOrEmpty) {
  SpscQueue<std::uint32_t> q(4);
  std::uint32_t v = 0;
  EXPECT_FALSE(q.try_pop(v));
  for (std::uint32_t round = 0; round < 3; ++round) {  // wraps the ring
    for (std::uint32_t i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(10 * round + i));
    EXPECT_FALSE(q.try_push(99));
    EXPECT_EQ(q.size_approx(), 4u);
    for (std::uint32_t i = 0; i < 4; ++i) {
      ASSERT_TRUE(q.try_pop(v));
      EXPECT_EQ(v, 10 * round + i);
    }
    EXPECT_FALSE(q.try_pop(v));
  }
}

TEST(SpscQueue, TwoThreadsSeeEveryValueOnceInOrder) {
  constexpr std::uint64_t kValues = 300'000;
  SpscQueue<std::uint64_t> q(16);  // small: the ring wraps and fills constantly
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::atomic<bool> timed_out{false};
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kValues;) {
      if (q.try_push(i)) {
        ++i;
      } else if (std::chrono::steady_clock::now() > deadline) {
        timed_out = true;
        return;
      } else {
        std::this_thread::yield();  // the machine may have fewer free cores than threads
      }
    }
  });
  std::uint64_t expected = 1, out_of_order = 0;
  while (expected <= kValues && !timed_out) {
    std::uint64_t v = 0;
    if (q.try_pop(v)) {
      if (v != expected) ++out_of_order;
      expected = v + 1;
    } else if (std::chrono::steady_clock::now() > deadline) {
      timed_out = true;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  ASSERT_FALSE(timed_out);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(expected, kValues + 1);
}

}  // namespace
}  // namespace orbitmon::firmware
