#pragma once
// Lock-free publication of the latest value from one writer to any number of readers: a seqlock
// (DESIGN.md §1, §6). The writer never waits; a reader retries only while a write is in progress
// (a copy of a few hundred bytes), so it always gets one whole, consistent value — never fields of
// two different frames. The data lives in relaxed atomic words, with the fences of Boehm's
// "Can seqlocks get along with programming language memory models?" (2012), so the scheme is
// race-free in the C++ memory model, not merely on x86.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace orbitmon::firmware {

template <typename T>
class Snapshot {
  static_assert(std::is_trivially_copyable_v<T>, "copied as plain words");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
  static constexpr std::size_t kWords =
      (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  using Words = std::array<std::uint64_t, kWords>;

 public:
  explicit Snapshot(const T& initial = T{}) noexcept { publish(initial); }
  Snapshot(const Snapshot&) = delete;
  Snapshot& operator=(const Snapshot&) = delete;

  // Writer only (one thread). Never blocks.
  void publish(const T& value) noexcept {
    Words words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t s = sequence_.load(std::memory_order_relaxed);
    sequence_.store(s + 1, std::memory_order_relaxed);  // odd: write in progress
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_relaxed);
    sequence_.store(s + 2, std::memory_order_release);
  }

  // Any thread. The latest complete value.
  [[nodiscard]] T read() const noexcept {
    Words words{};
    for (;;) {
      const std::uint64_t before = sequence_.load(std::memory_order_acquire);
      if ((before & 1u) == 0) {
        for (std::size_t i = 0; i < kWords; ++i) {
          words[i] = words_[i].load(std::memory_order_relaxed);
        }
        std::atomic_thread_fence(std::memory_order_acquire);
        if (sequence_.load(std::memory_order_relaxed) == before) break;
      }
    }
    T out;
    std::memcpy(static_cast<void*>(&out), words.data(), sizeof(T));  // trivially copyable
    return out;
  }

  // Publications so far (the initial value counts as one).
  [[nodiscard]] std::uint64_t publications() const noexcept {
    return sequence_.load(std::memory_order_acquire) / 2;
  }

 private:
  alignas(64) std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace orbitmon::firmware
