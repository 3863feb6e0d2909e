#pragma once
// The MPU-9250 driver's anomaly counters: one named counter per kind of trouble (DESIGN.md §6,
// §10), incremented on the real-time thread and read from any other (Modbus, orbitctl status).
// They only ever increase; a reader computes rates from differences.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace orbitmon::firmware {

enum class DriverCounter : std::uint8_t {
  bad_register,       // a configuration register read back wrong (configure or running re-check)
  bad_transfer,       // a bus transfer failed, or returned an impossible FIFO count
  fifo_overflow,      // the FIFO was found full: samples were lost
  fifo_reset,         // FIFO resets for any reason, start-up included
  resync,             // record framing lost (temperature slot or duplicate pairing): FIFO reset
  missed_deadline,    // the FIFO was more than 3/4 full when drained: service() came late
  full_reset,         // the chip was reset after bus failures, a failed configure or reset
  who_am_i_rejected,  // a chip answered with an unsupported WHO_AM_I
  chip_missing,       // a reset attempt found no chip answering
};

inline constexpr std::size_t kDriverCounterCount = 9;

inline constexpr std::array<DriverCounter, kDriverCounterCount> kAllDriverCounters{
    DriverCounter::bad_register,  DriverCounter::bad_transfer,
    DriverCounter::fifo_overflow, DriverCounter::fifo_reset,
    DriverCounter::resync,        DriverCounter::missed_deadline,
    DriverCounter::full_reset,    DriverCounter::who_am_i_rejected,
    DriverCounter::chip_missing,
};

// Stable snake_case names: Modbus map and `orbitctl status` use them as keys.
[[nodiscard]] constexpr std::string_view name(DriverCounter c) noexcept {
  switch (c) {
    case DriverCounter::bad_register:
      return "bad_register";
    case DriverCounter::bad_transfer:
      return "bad_transfer";
    case DriverCounter::fifo_overflow:
      return "fifo_overflow";
    case DriverCounter::fifo_reset:
      return "fifo_reset";
    case DriverCounter::resync:
      return "resync";
    case DriverCounter::missed_deadline:
      return "missed_deadline";
    case DriverCounter::full_reset:
      return "full_reset";
    case DriverCounter::who_am_i_rejected:
      return "who_am_i_rejected";
    case DriverCounter::chip_missing:
      return "chip_missing";
  }
  return "unknown";
}

// A copy of all counters at one moment.
struct DriverCounters {
  std::array<std::uint64_t, kDriverCounterCount> values{};

  [[nodiscard]] std::uint64_t operator[](DriverCounter c) const noexcept {
    return values[static_cast<std::size_t>(c)];
  }
};

// Written by one thread (the driver's), read by any: relaxed atomics, no locks.
class DriverCounterSet {
 public:
  void increment(DriverCounter c) noexcept {
    counters_[static_cast<std::size_t>(c)].fetch_add(1, std::memory_order_relaxed);
  }
  [[nodiscard]] DriverCounters snapshot() const noexcept {
    DriverCounters out;
    for (std::size_t i = 0; i < kDriverCounterCount; ++i) {
      out.values[i] = counters_[i].load(std::memory_order_relaxed);
    }
    return out;
  }

 private:
  std::array<std::atomic<std::uint64_t>, kDriverCounterCount> counters_{};
};

}  // namespace orbitmon::firmware
