#pragma once
// The most recent chip samples, indexed by their position on the chip's sample line, with the
// per-sample facts frames report (flags, temperature). Values are stored twice (mirrored ring)
// so any window of up to `capacity` samples is contiguous for the filter's inner loop.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace orbitmon::firmware::acquisition {

// Flags and temperature of the chip samples an output sample stands for.
struct SideData {
  std::uint16_t flags = 0;
  double temperature_sum_c = 0.0;
  std::uint32_t samples = 0;
  void merge(const SideData& o) noexcept {
    flags |= o.flags;
    temperature_sum_c += o.temperature_sum_c;
    samples += o.samples;
  }
};

class SampleHistory {
 public:
  explicit SampleHistory(std::size_t capacity);  // power of two; allocates; throws otherwise

  // A discontinuity: the next sample pushed has position `index`; nothing before it may be
  // combined with what follows.
  void restart(std::int64_t index) noexcept;
  void push(const std::array<double, 3>& counts, std::uint16_t flags,
            double temperature_c) noexcept;

  // Valid positions are [begin(), end()).
  [[nodiscard]] std::int64_t begin() const noexcept;
  [[nodiscard]] std::int64_t end() const noexcept { return end_; }
  // Contiguous values of `axis` for positions [first, first + count); requires
  // begin() <= first and first + count <= end().
  [[nodiscard]] const double* window(int axis, std::int64_t first) const noexcept {
    return &values_[static_cast<std::size_t>(axis)][static_cast<std::size_t>(first) & mask_];
  }

  // Side data of the samples not yet collected, up to and including `last`, each sample once.
  [[nodiscard]] SideData collect_through(std::int64_t last) noexcept;
  // Everything still uncollected.
  [[nodiscard]] SideData collect_all() noexcept { return collect_through(end_ - 1); }

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }

 private:
  std::size_t capacity_, mask_;
  std::array<std::vector<double>, 3> values_;  // 2 × capacity each (mirrored)
  std::vector<std::uint16_t> flags_;
  std::vector<float> temperature_c_;
  std::int64_t segment_begin_ = 0, end_ = 0, collected_ = 0;
};

}  // namespace orbitmon::firmware::acquisition
