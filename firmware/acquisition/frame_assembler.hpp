#pragma once
// Cuts the 2048 Hz sample stream into frames and works out what each frame says about itself:
// its start time, its best-estimate true sample rate, its mean temperature, its flags and its
// sequence number (docs/acquisition.md, "Frames").

#include <array>
#include <cstddef>
#include <cstdint>

#include "orbitmon/firmware/acquired_frame.hpp"
#include "sample_history.hpp"
#include "sample_position.hpp"

namespace orbitmon::firmware::acquisition {

class FrameAssembler {
 public:
  FrameAssembler(std::size_t frame_samples, double nominal_rate_hz);  // allocates the frame

  [[nodiscard]] bool empty() const noexcept { return filled_ == 0; }
  [[nodiscard]] bool full() const noexcept { return filled_ == frame_samples_; }
  // Starts a frame whose sample 0 sits at `start_time_ns` on the output grid. Requires empty().
  void begin(std::int64_t start_time_ns) noexcept;
  // Appends a computed sample (m/s²) taken at chip position `x`. A sample flagged resync
  // starts a new stretch of chip time; the rate estimate does not span it.
  void add(const std::array<double, 3>& ms2, const SamplePosition& x, std::uint16_t flags,
           const SideData& side) noexcept;
  // Appends a sample that could not be computed (NaN), with the reasons in `flags`.
  void add_missing(std::uint16_t flags, const SideData& side) noexcept;
  // Chip samples that belong to this frame but to no output sample (the end of a stretch).
  void add_side(const SideData& side) noexcept { side_.merge(side); }

  // Completes a full frame, using the chip rate measured now for its sample-rate estimate.
  // The result stays valid until the next sample is added.
  [[nodiscard]] const AcquiredFrame& finish(double chip_rate_hz, double chip_rate_rel_std) noexcept;

 private:
  // A stretch of consecutive computed samples from one segment of chip time.
  struct Run {
    std::size_t first = 0, last = 0;
    SamplePosition first_x, last_x;
    [[nodiscard]] std::size_t steps() const noexcept { return last - first; }
  };

  std::size_t frame_samples_;
  double nominal_rate_hz_;
  AcquiredFrame frame_;
  std::size_t filled_ = 0;
  std::uint64_t next_sequence_ = 0;
  std::uint16_t flags_ = 0;
  std::uint32_t missing_ = 0;
  SideData side_;
  Run run_, best_run_;
  bool in_run_ = false;
};

}  // namespace orbitmon::firmware::acquisition
