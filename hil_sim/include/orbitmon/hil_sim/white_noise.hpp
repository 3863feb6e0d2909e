#pragma once
// Deterministic white Gaussian noise addressed by (stream, sample time) instead of drawn from a
// sequential generator: the same seed and time always give the same value, whatever the order
// and however often a sample is asked for. A run is therefore reproducible under any clock, and
// the chip may sample at arbitrary (jittered, ±1 % rate) times.

#include <Eigen/Core>
#include <cstdint>

namespace orbitmon::hil_sim {

// Nanosecond key of a sample time in seconds (nearest ns): two samples closer than 1 ns share
// their noise, which no chip rate comes near.
[[nodiscard]] std::int64_t sample_key_ns(double t_s) noexcept;

class WhiteNoise {
 public:
  explicit WhiteNoise(std::uint64_t seed) noexcept : seed_(seed) {}

  // One N(0, 1) value for stream `stream` at time key t_ns. Streams are independent.
  [[nodiscard]] double normal(std::uint32_t stream, std::int64_t t_ns) const noexcept;

  // Three independent N(0, 1) values from streams first, first + 1, first + 2.
  [[nodiscard]] Eigen::Vector3d normal3(std::uint32_t first_stream,
                                        std::int64_t t_ns) const noexcept;

 private:
  std::uint64_t seed_;
};

}  // namespace orbitmon::hil_sim
