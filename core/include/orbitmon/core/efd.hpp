#pragma once
// First-harmonic elliptical Fourier descriptor of the (p1, p2) orbit, done right for a
// time-sampled trajectory: the cos/sin coefficients at the fitted ω by least squares (time, not
// arc length, is the parameter), which stays exact at non-integer period counts.

#include <cstddef>

#include "orbitmon/core/features.hpp"

namespace orbitmon::core {

// p1, p2: n samples at fs, orbit frequency freq_hz (from the sine fit). Semi-axes are the
// singular values of the 2 × 2 coefficient matrix [[a1, b1], [a2, b2]].
[[nodiscard]] Ellipse first_harmonic_ellipse(const double* p1, const double* p2, std::size_t n,
                                             double sample_rate_hz, double freq_hz);

}  // namespace orbitmon::core
