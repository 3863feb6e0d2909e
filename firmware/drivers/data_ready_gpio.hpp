#pragma once
// The MPU-9250's optional data-ready line (INT, RAW_RDY_EN) through libgpiod v1, used only to
// estimate the chip's sample rate from kernel edge timestamps. Never the acquisition clock:
// libgpiod v1 (kernel uAPI v1) queues at most 16 events per line and drops newer ones when the
// queue is full, so at 8 kHz most edges are lost between polls (DESIGN.md §4).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace orbitmon::firmware {

// Rate of a periodic edge train from batches of timestamps. Within one batch the events are
// consecutive (the kernel drops new events when its queue is full, never ones in the middle), so
// a batch of n events spans exactly n - 1 periods; gaps between batches are never used.
class EdgeRateEstimator {
 public:
  // Publishes a new estimate whenever `window_ns` of batch spans has accumulated. Once an
  // estimate exists, batches whose mean period is more than `max_deviation` (relative) off it
  // are rejected (an edge lost inside the kernel, a clock step).
  explicit EdgeRateEstimator(std::int64_t window_ns = 1'000'000'000, double max_deviation = 0.25);

  void add_batch(std::span<const std::int64_t> timestamps_ns) noexcept;
  [[nodiscard]] double rate_hz() const noexcept { return rate_hz_; }  // 0 until the first window
  [[nodiscard]] std::uint64_t rejected_batches() const noexcept { return rejected_; }
  void reset() noexcept;

 private:
  std::int64_t window_ns_;
  double max_deviation_;
  std::int64_t span_ns_ = 0;   // accumulated batch spans in the current window
  std::uint64_t periods_ = 0;  // accumulated periods in the current window
  double rate_hz_ = 0.0;
  std::uint64_t rejected_ = 0;
};

struct DataReadyConfig {
  std::string chip = "gpiochip0";  // name, path or number, as gpiod::chip's OPEN_LOOKUP takes it
  unsigned line_offset = 0;
};

class DataReadyGpio {
 public:
  // Requests rising-edge events on the line. Throws std::runtime_error naming chip and line
  // (startup code).
  explicit DataReadyGpio(const DataReadyConfig& config);
  ~DataReadyGpio();
  DataReadyGpio(const DataReadyGpio&) = delete;
  DataReadyGpio& operator=(const DataReadyGpio&) = delete;

  // Drains the line's queued events into the estimator without blocking. Real-time safe.
  void poll() noexcept;

  [[nodiscard]] double edge_rate_hz() const noexcept { return estimator_.rate_hz(); }
  [[nodiscard]] std::uint64_t edges_seen() const noexcept { return edges_; }
  [[nodiscard]] const EdgeRateEstimator& estimator() const noexcept { return estimator_; }

 private:
  struct Line;  // keeps gpiod.hpp out of this header
  std::unique_ptr<Line> line_;
  EdgeRateEstimator estimator_;
  std::uint64_t edges_ = 0;
};

}  // namespace orbitmon::firmware
