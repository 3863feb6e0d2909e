#pragma once
// Bounded lock-free queue for exactly one producer thread and one consumer thread. Used for
// frame indices between the real-time acquisition thread and the processing thread, where
// neither side may block the other (DESIGN.md §6).

#include <atomic>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace orbitmon::firmware {

template <typename T>
class SpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "slots are copied without constructors");
  static_assert(std::atomic<std::size_t>::is_always_lock_free);

 public:
  // Storage is allocated here, once; capacity must be a power of two (index masking).
  explicit SpscQueue(std::size_t capacity)
      : slots_(std::make_unique<T[]>(checked(capacity))), mask_(capacity - 1) {}
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  // Producer only. False when full; never blocks.
  bool try_push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ > mask_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);  // see the consumer's progress
      if (head - cached_tail_ > mask_) return false;
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);  // publishes the slot's contents
    return true;
  }

  // Consumer only. False when empty; never blocks.
  bool try_pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);  // see the producer's slots
      if (tail == cached_head_) return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);  // hands the slot back to the producer
    return true;
  }

  [[nodiscard]] std::size_t capacity() const noexcept { return mask_ + 1; }
  // Either side; exact only when the other side is idle.
  [[nodiscard]] std::size_t size_approx() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  static std::size_t checked(std::size_t capacity) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0) {
      throw std::invalid_argument("SpscQueue capacity must be a power of two >= 2");
    }
    return capacity;
  }

  std::unique_ptr<T[]> slots_;
  std::size_t mask_;
  // Free-running counters (wrap-around is harmless in unsigned arithmetic), each on its own
  // cache line with the other side's cached copy, so the two threads do not share lines.
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot to write; written by the producer
  std::size_t cached_tail_ = 0;                   // producer's last view of tail_
  alignas(64) std::atomic<std::size_t> tail_{0};  // next slot to read; written by the consumer
  std::size_t cached_head_ = 0;                   // consumer's last view of head_
};

}  // namespace orbitmon::firmware
