#include "orbitmon/firmware/acquisition_thread.hpp"

#include <stdexcept>

#include "acquisition_loop.hpp"
#include "realtime.hpp"

namespace orbitmon::firmware {

AcquisitionThread::AcquisitionThread(AccelSource& source, Clock& clock, FramePool& pool,
                                     const AcquisitionConfig& config)
    : config_(config) {
  if (pool.samples_per_frame() != static_cast<Eigen::Index>(config.frame_samples)) {
    throw std::invalid_argument(
        "acquisition: the frame pool's frame size differs from "
        "frame_samples");
  }
  loop_ = std::make_unique<AcquisitionLoop>(source, clock, pool, config_, counters_);
}

AcquisitionThread::~AcquisitionThread() {
  stop();
}

RealtimeStatus AcquisitionThread::start() {
  if (thread_.joinable()) throw std::logic_error("acquisition thread already running");
  RealtimeStatus status;
  std::string warning;
  if (config_.realtime) {
    warning = acquisition::lock_process_memory();
    status.memory_locked = warning.empty();
  }
  stop_requested_.store(false, std::memory_order_relaxed);
  thread_ = std::thread([this] { thread_main(); });
  if (config_.realtime) {
    const std::string why =
        acquisition::make_fifo_scheduled(thread_.native_handle(), config_.realtime_priority);
    status.fifo_scheduling = why.empty();
    if (!why.empty()) warning += (warning.empty() ? "" : "; ") + why;
  }
  if (!warning.empty()) {
    status.warning = "acquisition runs without full real-time guarantees: " + warning;
  }
  return status;
}

void AcquisitionThread::stop() noexcept {
  if (!thread_.joinable()) return;
  stop_requested_.store(true, std::memory_order_relaxed);
  thread_.join();
}

void AcquisitionThread::run_inline(std::size_t iterations) {
  if (thread_.joinable()) throw std::logic_error("run_inline while the thread is running");
  for (std::size_t i = 0; i < iterations; ++i) loop_->run_once();
}

std::int64_t AcquisitionThread::output_delay_ns() const noexcept {
  return loop_->pipeline().output_delay_ns();
}

void AcquisitionThread::thread_main() noexcept {
  acquisition::prefault_stack();  // no page faults on the stack under mlockall
  while (!stop_requested_.load(std::memory_order_relaxed)) loop_->run_once();
}

}  // namespace orbitmon::firmware
