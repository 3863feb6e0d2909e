#pragma once
// Spectral features: eq. (29)-(32) per principal component, and per machine axis the RMS,
// ISO 10816 band velocity, peak, crest factor and kurtosis.

#include <complex>
#include <vector>

#include "orbitmon/core/analysis_config.hpp"
#include "orbitmon/core/features.hpp"
#include "orbitmon/core/fft.hpp"
#include "orbitmon/core/frame.hpp"

namespace orbitmon::core {

class SpectralAnalyzer {
 public:
  explicit SpectralAnalyzer(const AnalysisConfig& config);

  // a_max, f_max (Hann window, scalloping-corrected interpolation, mean removed), v_max and
  // s_max of x[0..n) sampled at fs. Bins below config.min_frequency_hz are ignored.
  [[nodiscard]] SpectralPeak peak(const double* x, std::size_t n, double sample_rate_hz);

  // Time-domain statistics over x[0..n_time) (whole periods when trimmed), and the ISO band
  // RMS velocity from the spectrum of x[0..n_fft) (the whole frame).
  [[nodiscard]] AxisStatistics axis_statistics(const double* x, std::size_t n_time,
                                               std::size_t n_fft, double sample_rate_hz);

 private:
  AnalysisConfig config_;
  RealFft fft_;
  std::vector<std::complex<double>> spectrum_;
};

}  // namespace orbitmon::core
