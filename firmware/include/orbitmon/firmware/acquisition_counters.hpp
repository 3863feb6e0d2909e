#pragma once
// What the acquisition thread counts instead of logging. Written by that thread only, read by
// any thread (relaxed atomics: each value is individually current, not a consistent set).

#include <atomic>
#include <cstdint>

namespace orbitmon::firmware {

struct AcquisitionStats {
  std::uint64_t wakeups = 0;
  std::uint64_t missed_deadlines = 0;    // woke up more than one period late
  std::int64_t wake_latency_max_ns = 0;  // worst lateness of a wake-up
  std::int64_t wake_latency_sum_ns = 0;  // sum over wakeups (mean = sum / wakeups)
  std::uint64_t reads = 0;
  std::uint64_t input_samples = 0;       // chip samples taken from the source
  std::uint64_t full_reads = 0;          // reads that filled the whole read buffer
  std::uint64_t fifo_overflows = 0;      // reads flagged overflow
  std::uint64_t misaligned_reads = 0;    // reads flagged misaligned
  std::uint64_t sensor_fault_reads = 0;  // reads flagged sensor_fault
  std::uint64_t silent_gaps = 0;         // count/clock mismatch without a driver flag
  std::uint64_t resyncs = 0;             // time base re-established after a gap
  std::uint64_t saturated_samples = 0;   // chip samples at full scale
  std::uint64_t output_samples = 0;      // 2048 Hz samples produced (NaN ones included)
  std::uint64_t missing_samples = 0;     // of which NaN (no chip data around them)
  std::uint64_t late_samples = 0;        // of which NaN because chip data arrived too late
  std::uint64_t frames_completed = 0;
  std::uint64_t frames_published = 0;
  std::uint64_t frames_dropped = 0;  // no free frame in the pool
  double chip_rate_hz = 0.0;         // current estimate of the chip's sample rate
  double chip_rate_rel_std = 0.0;
  bool rate_settled = false;
};

class AcquisitionCounters {
  // A single writer: load + store is enough and avoids read-modify-write loops on ARM.
  template <typename T>
  struct Value {
    static_assert(std::atomic<T>::is_always_lock_free, "the real-time loop must not lock");
    std::atomic<T> v{};
    void add(T n) noexcept {
      v.store(v.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
    }
    void set(T n) noexcept { v.store(n, std::memory_order_relaxed); }
    void raise_to(T n) noexcept {
      if (n > v.load(std::memory_order_relaxed)) v.store(n, std::memory_order_relaxed);
    }
    [[nodiscard]] T get() const noexcept { return v.load(std::memory_order_relaxed); }
  };

 public:
  Value<std::uint64_t> wakeups, missed_deadlines, reads, input_samples, full_reads, fifo_overflows,
      misaligned_reads, sensor_fault_reads, silent_gaps, resyncs, saturated_samples, output_samples,
      missing_samples, late_samples, frames_completed, frames_published, frames_dropped;
  Value<std::int64_t> wake_latency_max_ns, wake_latency_sum_ns;
  Value<double> chip_rate_hz, chip_rate_rel_std;
  Value<bool> rate_settled;

  [[nodiscard]] AcquisitionStats snapshot() const noexcept {
    AcquisitionStats s;
    s.wakeups = wakeups.get();
    s.missed_deadlines = missed_deadlines.get();
    s.wake_latency_max_ns = wake_latency_max_ns.get();
    s.wake_latency_sum_ns = wake_latency_sum_ns.get();
    s.reads = reads.get();
    s.input_samples = input_samples.get();
    s.full_reads = full_reads.get();
    s.fifo_overflows = fifo_overflows.get();
    s.misaligned_reads = misaligned_reads.get();
    s.sensor_fault_reads = sensor_fault_reads.get();
    s.silent_gaps = silent_gaps.get();
    s.resyncs = resyncs.get();
    s.saturated_samples = saturated_samples.get();
    s.output_samples = output_samples.get();
    s.missing_samples = missing_samples.get();
    s.late_samples = late_samples.get();
    s.frames_completed = frames_completed.get();
    s.frames_published = frames_published.get();
    s.frames_dropped = frames_dropped.get();
    s.chip_rate_hz = chip_rate_hz.get();
    s.chip_rate_rel_std = chip_rate_rel_std.get();
    s.rate_settled = rate_settled.get();
    return s;
  }
};

}  // namespace orbitmon::firmware
