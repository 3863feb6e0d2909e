#include "live_poller.hpp"

#include <memory>
#include <optional>

#include "runner/expectation_check.hpp"
#include "runner/live_decode.hpp"
#include "runner/modbus_connection.hpp"
#include "stress_daemon.hpp"

namespace orbitmon::hil_sim::stress {

namespace {

using Clock = std::chrono::steady_clock;
// Generous for one loopback request on a loaded machine; only a hung daemon reaches it.
constexpr std::chrono::milliseconds kResponseTimeout{1000};

}  // namespace

void count_frame(PollerCounts& c, std::uint64_t frame, std::chrono::nanoseconds span,
                 std::chrono::nanoseconds own_wait, std::chrono::nanoseconds burst_span) {
  if (frame == 0) return;  // nothing published yet
  if (c.first_frame == 0) {
    c.first_frame = frame;
  } else if (frame == c.last_frame + 1) {
    ++c.steps;
  } else if (frame > c.last_frame + 1) {
    ++c.gaps;
    const std::uint64_t missed = frame - c.last_frame - 1;
    c.frames_missed += missed;
    if (span <= burst_span) {
      ++c.burst_gaps;
      if (c.burst_frames.size() < PollerCounts::kKeptBursts) c.burst_frames.push_back(frame);
    } else {
      ++(own_wait * 2 > span ? c.late_poll_gaps : c.slow_answer_gaps);
      c.stall_missed += missed;
    }
  } else if (frame < c.last_frame) {
    ++c.backwards;
  }
  c.last_frame = frame;
}

LivePoller::LivePoller(int port, std::chrono::microseconds period,
                       std::chrono::microseconds burst_span)
    : port_(port), period_(period), burst_span_(burst_span), thread_([this] { run(); }) {}

LivePoller::~LivePoller() {
  stop();
  thread_.join();
}

void LivePoller::stop() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
}

PollerCounts LivePoller::counts() const {
  const std::lock_guard lock(mutex_);
  return counts_;
}

void LivePoller::run() {
  const std::uint32_t dropped_bit = runner::status_bit_mask("frames_dropped").value_or(0);
  std::unique_ptr<runner::ModbusConnection> link;
  auto next = Clock::now();
  std::optional<Clock::time_point> last_sent;      // of the last answered request
  std::optional<Clock::time_point> last_answered;  // when its answer came
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    std::string error;
    std::optional<runner::LiveValues> live;
    const auto t0 = Clock::now();
    try {
      if (!link)
        link = std::make_unique<runner::ModbusConnection>(port_, kUnitId, kResponseTimeout);
      if (const auto r = link->read_block(modbus_map::Block::live)) {
        live = runner::decode_live(*r);
      } else {
        error = link->last_error();
        link.reset();
      }
    } catch (const std::exception& e) {
      error = e.what();
      link.reset();
    }
    const auto t1 = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    lock.lock();
    PollerCounts& c = counts_;
    ++c.polls;
    if (!live) {
      ++c.failures;
      if (c.first_error.empty()) c.first_error = error;
    } else {
      c.max_latency_ms = std::max(c.max_latency_ms, ms);
      // From sending the previous answered request to this answer: the longest a value could
      // have been published between the two without being seen.
      const auto span = last_sent ? t1 - *last_sent : Clock::duration::zero();
      const auto own_wait = last_answered ? t0 - *last_answered : Clock::duration::zero();
      c.max_span_ms =
          std::max(c.max_span_ms, std::chrono::duration<double, std::milli>(span).count());
      last_sent = t0;
      last_answered = t1;
      if (live->has(dropped_bit)) ++c.frames_dropped_bit;
      count_frame(c, live->frame_counter, span, own_wait, burst_span_);
    }
    // A fixed cycle; a late cycle starts the next one from now (no burst of catch-up polls).
    next += period_;
    if (next < Clock::now()) next = Clock::now();
    wake_.wait_until(lock, next, [this] { return stop_; });
  }
}

}  // namespace orbitmon::hil_sim::stress
