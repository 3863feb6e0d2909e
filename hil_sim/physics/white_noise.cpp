#include "orbitmon/hil_sim/white_noise.hpp"

#include <cmath>
#include <numbers>

namespace orbitmon::hil_sim {

namespace {

// SplitMix64's finaliser: a bijective mix with full avalanche, enough to turn a counter into
// independent-looking uniform bits.
constexpr std::uint64_t mix(std::uint64_t z) noexcept {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// 53 random bits as a double in [0, 1).
constexpr double unit_interval(std::uint64_t bits) noexcept {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

}  // namespace

std::int64_t sample_key_ns(double t_s) noexcept {
  return std::llround(t_s * 1e9);
}

double WhiteNoise::normal(std::uint32_t stream, std::int64_t t_ns) const noexcept {
  const std::uint64_t key =
      mix(seed_ ^ mix(static_cast<std::uint64_t>(stream) ^ mix(static_cast<std::uint64_t>(t_ns))));
  const double u1 = 1.0 - unit_interval(mix(key));  // (0, 1]: log stays finite
  const double u2 = unit_interval(mix(key ^ 0x5851f42d4c957f2dULL));
  // Box-Muller, one of the pair.
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Eigen::Vector3d WhiteNoise::normal3(std::uint32_t first_stream, std::int64_t t_ns) const noexcept {
  return {normal(first_stream, t_ns), normal(first_stream + 1, t_ns),
          normal(first_stream + 2, t_ns)};
}

}  // namespace orbitmon::hil_sim
