#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "orbitmon/firmware/clock.hpp"
#include "orbitmon/hil_sim/virtual_clock.hpp"

namespace orbitmon::hil_sim {
namespace {

using namespace std::chrono_literals;

// Spins (yielding) until pred() or a generous wall-clock deadline: bounded, no fixed sleeps.
template <typename Pred>
bool eventually(Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

TEST(VirtualClock, TimeMovesOnlyWhenAskedAndNeverBack) {
  VirtualClock clock(1000);
  EXPECT_EQ(clock.now_ns(), 1000);
  EXPECT_EQ(clock.now_ns(), 1000);  // reading does not advance
  clock.sleep_until(5000);
  EXPECT_EQ(clock.now_ns(), 5000);  // wakes exactly on time
  clock.sleep_until(2000);          // the past: returns at once, time stays
  EXPECT_EQ(clock.now_ns(), 5000);
  clock.advance_by(250);
  EXPECT_EQ(clock.now_ns(), 5250);
  clock.advance_by(-100);
  EXPECT_EQ(clock.now_ns(), 5250);
  clock.advance_to(9000);
  EXPECT_EQ(clock.now_ns(), 9000);
}

TEST(VirtualClock, UsableThroughTheFirmwareClockInterface) {
  VirtualClock v;
  firmware::Clock& clock = v;
  const std::int64_t period = 250'000;  // 4 kHz
  std::int64_t next = clock.now_ns();
  for (int k = 0; k < 4000; ++k) {
    next += period;
    clock.sleep_until(next);
  }
  EXPECT_EQ(clock.now_ns(), 4000 * period);  // one virtual second, at once
}

TEST(VirtualClock, TwoSleepingThreadsKeepTimeMonotonic) {
  VirtualClock clock;
  constexpr int kSteps = 20000;
  std::atomic<bool> done{false};
  std::atomic<bool> went_back{false};
  std::thread observer([&] {
    std::int64_t last = clock.now_ns();
    while (!done.load()) {
      const std::int64_t now = clock.now_ns();
      if (now < last) went_back = true;
      last = now;
    }
  });
  auto sleeper = [&](std::int64_t first, bool* late) {
    for (int k = 0; k < kSteps; ++k) {
      const std::int64_t t = first + 2 * static_cast<std::int64_t>(k);
      clock.sleep_until(t);
      if (clock.now_ns() < t) *late = true;  // returned before its wake-up time
    }
  };
  bool late_a = false;
  bool late_b = false;
  std::thread a(sleeper, 0, &late_a);
  std::thread b(sleeper, 1, &late_b);
  a.join();
  b.join();
  done = true;
  observer.join();
  EXPECT_FALSE(went_back.load());
  EXPECT_FALSE(late_a);
  EXPECT_FALSE(late_b);
  EXPECT_EQ(clock.now_ns(), 1 + 2 * (kSteps - 1));
}

TEST(VirtualClock, HorizonHoldsTheDriverBack) {
  VirtualClock clock;
  clock.set_horizon(0);
  constexpr int kWakeups = 200;
  constexpr std::int64_t kPeriod = 1'000'000;
  std::atomic<int> woke{0};
  std::thread driver([&] {
    for (int k = 1; k <= kWakeups; ++k) {
      clock.sleep_until(k * kPeriod);
      woke = k;
    }
  });
  for (int k = 1; k <= kWakeups; ++k) {
    clock.set_horizon(k * kPeriod);
    ASSERT_TRUE(eventually([&] { return woke.load() == k; })) << "wake-up " << k;
    // The driver now sleeps towards (k+1)·period and must be stuck at the horizon.
    ASSERT_TRUE(eventually([&] { return clock.now_ns() == k * kPeriod; }));
    std::this_thread::yield();
    EXPECT_LE(clock.now_ns(), clock.horizon_ns());
  }
  clock.clear_horizon();
  driver.join();
  EXPECT_EQ(clock.now_ns(), kWakeups * kPeriod);
}

TEST(MonotonicClock, SleepsUntilAnAbsoluteTime) {
  firmware::MonotonicClock clock;
  const std::int64_t t0 = clock.now_ns();
  EXPECT_GT(t0, 0);
  const std::int64_t target = t0 + 2'000'000;
  clock.sleep_until(target);
  EXPECT_GE(clock.now_ns(), target);
  clock.sleep_until(t0);  // in the past: returns at once
  EXPECT_GE(clock.now_ns(), target);
  clock.sleep_until(-5);  // nonsense times must not hang or crash
}

}  // namespace
}  // namespace orbitmon::hil_sim
