#pragma once
// Preallocated frames shared by the acquisition thread (producer) and the processing thread
// (consumer). Frames move by index through two lock-free SPSC queues: `ready` (producer →
// consumer) and `free` (consumer → producer). Nothing allocates, locks or blocks after
// construction; when no frame is free the newest frame is dropped and counted.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "orbitmon/firmware/acquired_frame.hpp"
#include "orbitmon/firmware/spsc_queue.hpp"

namespace orbitmon::firmware {

class FramePool {
 public:
  // `frame_count` frames of 3 × `samples_per_frame`, allocated here. Throws on zero sizes.
  FramePool(std::size_t frame_count, Eigen::Index samples_per_frame);
  FramePool(const FramePool&) = delete;
  FramePool& operator=(const FramePool&) = delete;

  // Producer side (one thread). Copies `completed` into a free frame and queues it. False when
  // every frame is queued or held by the consumer: the frame is dropped and counted.
  bool publish(const AcquiredFrame& completed) noexcept;

  // Consumer side (one thread). The oldest queued frame, or nullptr. It stays the consumer's
  // until passed to release(); frames are delivered in publication order.
  [[nodiscard]] const AcquiredFrame* pop() noexcept;
  void release(const AcquiredFrame* frame) noexcept;

  [[nodiscard]] std::size_t frame_count() const noexcept { return frames_.size(); }
  [[nodiscard]] Eigen::Index samples_per_frame() const noexcept { return samples_per_frame_; }
  // Either thread (relaxed).
  [[nodiscard]] std::uint64_t published() const noexcept {
    return published_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t dropped() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }

 private:
  std::vector<AcquiredFrame> frames_;
  Eigen::Index samples_per_frame_;
  SpscQueue<std::uint32_t> ready_;  // filled frames, oldest first
  SpscQueue<std::uint32_t> free_;   // frames the producer may fill
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace orbitmon::firmware
