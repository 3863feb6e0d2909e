#include "acquisition_loop.hpp"

#include <span>

namespace orbitmon::firmware {

void AcquisitionLoop::PoolSink::on_frame(const AcquiredFrame& frame) noexcept {
  if (pool_.publish(frame)) {
    counters_.frames_published.add(1);
  } else {
    counters_.frames_dropped.add(1);
  }
}

AcquisitionLoop::AcquisitionLoop(AccelSource& source, Clock& clock, FramePool& pool,
                                 const AcquisitionConfig& config, AcquisitionCounters& counters)
    : source_(source),
      clock_(clock),
      counters_(counters),
      period_ns_(config.period_ns),
      sink_(pool, counters),
      pipeline_(config, source.nominal_rate_hz(), sink_, counters),
      buffer_(config.read_buffer_samples) {}

void AcquisitionLoop::run_once() noexcept {
  if (!started_) {
    next_wake_ns_ = clock_.now_ns() + period_ns_;
    started_ = true;
  }
  clock_.sleep_until(next_wake_ns_);
  const std::int64_t woke = clock_.now_ns();
  const std::int64_t late = woke > next_wake_ns_ ? woke - next_wake_ns_ : 0;
  counters_.wakeups.add(1);
  counters_.wake_latency_sum_ns.add(late);
  counters_.wake_latency_max_ns.raise_to(late);
  if (late > period_ns_) counters_.missed_deadlines.add(1);

  const FifoRead read = source_.service(std::span<RawAccel>(buffer_));
  pipeline_.process(read, std::span<const RawAccel>(buffer_));

  // Keep the schedule's phase; slots already missed are skipped rather than run back to back.
  next_wake_ns_ += period_ns_;
  if (woke >= next_wake_ns_)
    next_wake_ns_ += (woke - next_wake_ns_) / period_ns_ * period_ns_ + period_ns_;
}

}  // namespace orbitmon::firmware
