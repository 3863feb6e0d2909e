#include "data_ready_gpio.hpp"

#include <gpiod.h>
#include <poll.h>

#include <array>
#include <cmath>
#include <gpiod.hpp>
#include <stdexcept>

namespace orbitmon::firmware {

EdgeRateEstimator::EdgeRateEstimator(std::int64_t window_ns, double max_deviation)
    : window_ns_(window_ns), max_deviation_(max_deviation) {}

void EdgeRateEstimator::add_batch(std::span<const std::int64_t> timestamps_ns) noexcept {
  if (timestamps_ns.size() < 2) return;
  for (std::size_t i = 1; i < timestamps_ns.size(); ++i) {
    if (timestamps_ns[i] <= timestamps_ns[i - 1]) {  // not a monotonic train: a clock step
      ++rejected_;
      return;
    }
  }
  const std::int64_t span = timestamps_ns.back() - timestamps_ns.front();
  const auto periods = static_cast<std::uint64_t>(timestamps_ns.size() - 1);
  if (rate_hz_ > 0.0) {
    const double batch_rate = static_cast<double>(periods) * 1e9 / static_cast<double>(span);
    if (std::abs(batch_rate - rate_hz_) > max_deviation_ * rate_hz_) {
      ++rejected_;
      return;
    }
  }
  span_ns_ += span;
  periods_ += periods;
  if (span_ns_ >= window_ns_) {
    rate_hz_ = static_cast<double>(periods_) * 1e9 / static_cast<double>(span_ns_);
    span_ns_ = 0;
    periods_ = 0;
  }
}

void EdgeRateEstimator::reset() noexcept {
  span_ns_ = 0;
  periods_ = 0;
  rate_hz_ = 0.0;
  rejected_ = 0;
}

struct DataReadyGpio::Line {
  gpiod::chip chip;
  gpiod::line line;
  int fd = -1;
};

DataReadyGpio::DataReadyGpio(const DataReadyConfig& config) : line_(std::make_unique<Line>()) {
  const std::string what =
      "data-ready GPIO " + config.chip + " line " + std::to_string(config.line_offset);
  try {
    line_->chip.open(config.chip, gpiod::chip::OPEN_LOOKUP);
    line_->line = line_->chip.get_line(config.line_offset);
    line_->line.request({"orbitmond-data-ready", gpiod::line_request::EVENT_RISING_EDGE, 0});
    line_->fd = line_->line.event_get_fd();
  } catch (const std::exception& e) {
    throw std::runtime_error(what + ": " + e.what());
  }
}

DataReadyGpio::~DataReadyGpio() = default;

void DataReadyGpio::poll() noexcept {
  constexpr unsigned kKernelQueue = 16;  // events per line in the v1 uAPI
  std::array<gpiod_line_event, kKernelQueue> events{};
  std::array<std::int64_t, kKernelQueue> stamps{};
  for (int round = 0; round < 4; ++round) {  // bounded: the queue refills at most this often
    pollfd p{line_->fd, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0 || (p.revents & POLLIN) == 0) return;
    const int n = gpiod_line_event_read_fd_multiple(line_->fd, events.data(), kKernelQueue);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      stamps[static_cast<std::size_t>(i)] =
          static_cast<std::int64_t>(events[static_cast<std::size_t>(i)].ts.tv_sec) * 1'000'000'000 +
          events[static_cast<std::size_t>(i)].ts.tv_nsec;
    }
    edges_ += static_cast<std::uint64_t>(n);
    estimator_.add_batch(std::span<const std::int64_t>(stamps.data(), static_cast<std::size_t>(n)));
  }
}

}  // namespace orbitmon::firmware
