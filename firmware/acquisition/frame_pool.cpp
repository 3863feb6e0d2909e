#include "orbitmon/firmware/frame_pool.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace orbitmon::firmware {

namespace {
std::size_t queue_capacity(std::size_t frames) {
  if (frames == 0) throw std::invalid_argument("FramePool needs at least one frame");
  return std::bit_ceil(std::max<std::size_t>(frames, 2));
}
}  // namespace

FramePool::FramePool(std::size_t frame_count, Eigen::Index samples_per_frame)
    : frames_(frame_count),
      samples_per_frame_(samples_per_frame),
      ready_(queue_capacity(frame_count)),
      free_(queue_capacity(frame_count)) {
  if (samples_per_frame <= 0) throw std::invalid_argument("FramePool frames need samples");
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    frames_[i].frame.samples.setZero(core::kAxes, samples_per_frame);
    free_.try_push(static_cast<std::uint32_t>(i));  // before any thread runs: all free
  }
}

bool FramePool::publish(const AcquiredFrame& completed) noexcept {
  std::uint32_t index = 0;
  if (completed.frame.samples.cols() != samples_per_frame_ || !free_.try_pop(index)) {
    dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;
  }
  copy_frame(completed, frames_[index]);
  // Cannot fail: the ready queue holds every frame the pool has.
  ready_.try_push(index);
  published_.store(published_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  return true;
}

const AcquiredFrame* FramePool::pop() noexcept {
  std::uint32_t index = 0;
  if (!ready_.try_pop(index)) return nullptr;
  return &frames_[index];
}

void FramePool::release(const AcquiredFrame* frame) noexcept {
  if (frame == nullptr) return;
  free_.try_push(static_cast<std::uint32_t>(frame - frames_.data()));
}

}  // namespace orbitmon::firmware
