// service() must not allocate (DESIGN.md §6): every state and fault path of the driver, over the
// simulated chip, with global operator new counting while armed. The replacement is program-wide
// but only counts between arm() and disarm().

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "mpu9250_driver.hpp"
#include "orbitmon/hil_sim/chip_signal.hpp"
#include "orbitmon/hil_sim/sim_mpu9250.hpp"
#include "test_clock.hpp"

namespace {

std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace orbitmon::firmware {
namespace {

std::string* g_sink = nullptr;  // keeps the self-check's allocation observable

TEST(DriverAllocation, TheCounterSeesAllocations) {
  g_allocations = 0;
  g_armed = true;
  g_sink = new std::string(100, 'x');
  g_armed = false;
  delete g_sink;
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(DriverAllocation, ServiceNeverAllocatesOnAnyPath) {
  for (const auto flavor : {hil_sim::SimBusFlavor::spi, hil_sim::SimBusFlavor::i2c}) {
    testing::ManualClock clock;
    hil_sim::SineSignal signal({0.0, 0.0, 9.81}, {30.0, 10.0, 0.0}, 15.37);
    hil_sim::SimMpu9250 chip(clock, signal, {.flavor = flavor, .seed = 5});
    Mpu9250Driver driver(chip, clock,
                         {.bus = flavor == hil_sim::SimBusFlavor::spi ? BusKind::spi : BusKind::i2c,
                          .max_read_bytes = 32});
    std::array<RawAccel, Mpu9250Driver::kFullFifoSamples> out{};
    const auto run = [&](int ms) {
      for (int i = 0; i < ms; ++i) {
        clock.advance_ms(1);
        (void)driver.service(out);
      }
    };
    g_allocations = 0;
    g_armed = true;
    run(300);              // start-up
    clock.advance_ms(20);  // overflow
    run(50);
    chip.drop_fifo_bytes(2);  // resync
    run(50);
    chip.corrupt_register(0x1C, 0x00);  // re-check, reconfigure
    run(50);
    chip.set_transfer_error_probability(0.05);  // bad transfers
    run(200);
    chip.set_transfer_error_probability(0.0);
    chip.unplug();  // full reset, no chip
    run(300);
    chip.replug();
    run(400);
    g_armed = false;
    EXPECT_EQ(g_allocations.load(), 0);
    EXPECT_EQ(driver.status().state, DriverState::fifo_read);
  }
}

}  // namespace
}  // namespace orbitmon::firmware
