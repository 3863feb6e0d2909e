#pragma once
// Statistical PDF method, eq. (33)-(36): the histogram of a principal component modelled as an
// arcsine PDF (the amplitude distribution of a sine of amplitude R) convolved with a Gaussian
// (σ, μ). Bin probabilities are exact differences of the model's CDF, never PDF values at bin
// centres (the arcsine PDF is singular at ±R). Fitted by Nelder-Mead on the L1 norm (36).

#include <cstddef>
#include <vector>

#include "orbitmon/core/analysis_config.hpp"
#include "orbitmon/core/features.hpp"

namespace orbitmon::core {

// CDF of (R cos θ, θ uniform) + N(μ, σ²) at x. R ≥ 0, σ ≥ 0 (either may be 0).
[[nodiscard]] double arcsine_gauss_cdf(double x, double R, double sigma, double mu);

class PdfFitter {
 public:
  explicit PdfFitter(const AnalysisConfig& config);

  // Fits x[0..n). No allocation once constructed (buffers sized from config.max_samples).
  [[nodiscard]] PdfFit fit(const double* x, std::size_t n);

 private:
  AnalysisConfig config_;
  std::vector<double> counts_;  // normalised histogram (probabilities per bin)
  std::vector<double> edges_;
};

}  // namespace orbitmon::core
