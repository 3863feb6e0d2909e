#pragma once
// Real-input FFT planned once for a fixed length (Eigen's FFT module, KissFFT backend, MPL2):
// after the first call for a length no call allocates.

#include <complex>
#include <cstddef>
#include <unsupported/Eigen/FFT>
#include <vector>

namespace orbitmon::core {

class RealFft {
 public:
  // Reserves buffers for inputs up to max_n samples.
  explicit RealFft(std::size_t max_n);

  // Hann-windowed, mean-removed one-sided spectrum of x[0..n): bins 0..n/2 into `out`
  // (resized only if capacity is short, i.e. never after warm-up). Returns the window sum
  // Σw, which scales a bin magnitude to an amplitude (A ≈ 2|X|/Σw on bin).
  double hann_spectrum(const double* x, std::size_t n, std::vector<std::complex<double>>& out);

  // Plain rectangular-window spectrum of x[0..n) (mean kept), for the FFT-peak reference.
  void spectrum(const double* x, std::size_t n, std::vector<std::complex<double>>& out);

  [[nodiscard]] double window_power_sum(std::size_t n) const;  // Σw² for the Hann window

 private:
  void ensure_window(std::size_t n);
  Eigen::FFT<double> fft_;
  std::vector<double> window_;
  std::vector<double> scratch_;
  std::size_t window_n_ = 0;
  double window_sum_ = 0.0;
  double window_power_ = 0.0;
};

// Hann-window interpolation around a local magnitude maximum at bin k (0 < k < n/2):
// fractional offset δ ∈ [-½, ½] from the ratio of the larger neighbour, and the amplitude
// corrected for scalloping. Exact for a single sinusoid far from other components.
struct InterpolatedPeak {
  double bin = 0.0;        // k + δ
  double amplitude = 0.0;  // of the sinusoid, same units as the input
};
[[nodiscard]] InterpolatedPeak interpolate_hann_peak(double mag_left, double mag_peak,
                                                     double mag_right, std::size_t k,
                                                     double window_sum);

}  // namespace orbitmon::core
