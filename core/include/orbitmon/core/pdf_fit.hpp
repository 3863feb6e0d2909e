#pragma once
// Statistical PDF method, eq. (33)-(36): the histogram of a principal component modelled as an
// arcsine PDF (the amplitude distribution of a sine of amplitude R) convolved with a Gaussian
// (σ, μ). Bin probabilities are exact differences of the model's CDF, never PDF values at bin
// centres (the arcsine PDF is singular at ±R). Fitted by Nelder-Mead on the L1 norm (36).

#include <cstddef>
#include <span>
#include <vector>

#include "orbitmon/core/analysis_config.hpp"
#include "orbitmon/core/features.hpp"

namespace orbitmon::core {

// CDF of (R cos θ, θ uniform) + N(μ, σ²) at x. R ≥ 0, σ ≥ 0 (either may be 0; both 0 is a
// point mass at μ). NaN for negative or non-finite parameters or NaN x. Absolute error ≤ 1e-5
// everywhere (≈ 2e-6 measured against brute-force integration, tests/core/pdf_fit_test.cpp),
// far below the Poisson noise of a histogram of a few thousand samples.
[[nodiscard]] double arcsine_gauss_cdf(double x, double R, double sigma, double mu);

class PdfFitter {
 public:
  explicit PdfFitter(const AnalysisConfig& config);

  // Fits x[0..n). No allocation once constructed (the histogram buffer is sized from
  // config.pdf_bins / the automatic maximum; everything else lives on the stack).
  // valid = false (all NaN) for n < kMinSamples, n > config.max_samples, a non-finite sample,
  // or zero spread.
  [[nodiscard]] PdfFit fit(const double* x, std::size_t n);

  // Automatic bin count when config.pdf_bins == 0: ⌈2 n^(1/3)⌉ (Rice rule), clamped to
  // [16, 64]. The range is [min, max] of the data.
  [[nodiscard]] static std::size_t automatic_bins(std::size_t n);

  // The objective (36) for arbitrary parameters against the histogram of the last fit():
  // Σ_j |P_model,j - P_hist,j| over the bins plus the model mass outside [min, max] (where the
  // histogram has none), so it is the L1 distance of the two distributions. R and σ enter by
  // absolute value. NaN before the first valid histogram.
  [[nodiscard]] double residual(double R, double sigma, double mu) const;

  // Histogram of the last fit() (empty when it was refused): probabilities per bin over
  // [histogram_low(), histogram_high()] in equal-width bins.
  [[nodiscard]] std::span<const double> histogram() const { return {counts_.data(), bins_}; }
  [[nodiscard]] double histogram_low() const { return lo_; }
  [[nodiscard]] double histogram_high() const { return hi_; }
  // Objective evaluations the last fit() used (0 when refused).
  [[nodiscard]] std::size_t evaluations() const { return evaluations_; }

  static constexpr std::size_t kMinSamples = 32;

 private:
  AnalysisConfig config_;
  std::vector<double> counts_;  // normalised histogram (probabilities per bin)
  std::size_t bins_ = 0;
  double lo_ = kNaN;
  double hi_ = kNaN;
  std::size_t evaluations_ = 0;
};

}  // namespace orbitmon::core
