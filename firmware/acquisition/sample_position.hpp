#pragma once
// A fractional position on the chip's sample index line: sample `index` + `frac` (0 ≤ frac < 1).
// Split so positions stay exact after years of samples (a double alone would lose the fraction).

#include <cmath>
#include <cstdint>

namespace orbitmon::firmware::acquisition {

struct SamplePosition {
  std::int64_t index = 0;
  double frac = 0.0;

  // `base` + `offset` samples, normalised.
  static SamplePosition at(std::int64_t base, double offset) noexcept {
    const double whole = std::floor(offset);
    return {base + static_cast<std::int64_t>(whole), offset - whole};
  }
};

// b − a in samples.
inline double samples_between(const SamplePosition& a, const SamplePosition& b) noexcept {
  return static_cast<double>(b.index - a.index) + (b.frac - a.frac);
}

}  // namespace orbitmon::firmware::acquisition
