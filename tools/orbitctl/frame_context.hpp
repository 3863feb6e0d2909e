#pragma once
// What orbitctl knows about a frame besides its Features: where it came from in the file.

#include <cstddef>

namespace orbitctl {

struct FrameContext {
  std::size_t index = 0;        // 0-based frame number in the file
  double t_start_s = 0.0;       // t of the frame's first sample, s
  std::size_t samples = 0;      // samples in the frame
  double sample_rate_hz = 0.0;  // the rate the frame was analysed at
};

}  // namespace orbitctl
