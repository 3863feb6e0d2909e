#pragma once
// Windowed-sinc fractional resampler: the band-limited value of the chip signal at any
// fractional sample position, so the caller can sample it on exactly the 2048 Hz monotonic
// grid (the position of each output comes from the rate estimator's time line; there is no
// fixed ratio to correct). Linear phase, no group delay: the value at position x is centred on
// x. Latency is half the filter (half_length() chip samples) plus the caller's margin.
// Chosen over libsoxr for these reasons; see docs/acquisition.md.

#include <array>

#include "polyphase_kernel.hpp"
#include "sample_history.hpp"
#include "sample_position.hpp"

namespace orbitmon::firmware::acquisition {

class Resampler {
 public:
  explicit Resampler(const LowpassSpec& spec) : kernel_(spec) {}

  // True when every tap for position `x` lies in the history's valid range.
  [[nodiscard]] bool can_evaluate(const SampleHistory& history,
                                  const SamplePosition& x) const noexcept;
  // The filtered value of each axis at `x` (in the history's units). Requires can_evaluate.
  [[nodiscard]] std::array<double, 3> evaluate(const SampleHistory& history,
                                               const SamplePosition& x) const noexcept;

  [[nodiscard]] const PolyphaseKernel& kernel() const noexcept { return kernel_; }
  [[nodiscard]] int half_length() const noexcept { return kernel_.half_length(); }

 private:
  PolyphaseKernel kernel_;
};

}  // namespace orbitmon::firmware::acquisition
