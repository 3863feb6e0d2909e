#include "orbitmon/core/spectral.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace orbitmon::core {

namespace {

// Frames shorter than this carry no usable spectrum (and no meaningful statistics).
constexpr std::size_t kMinSamples = 8;

// After mean removal a constant input leaves only rounding noise, of order ε·max|x| per sample;
// its interpolated "amplitude" is ≲ ε·max|x|·√(8/(3n)). Anything below this fraction of the
// input scale is treated as "no signal" (a real accelerometer never gets near it).
constexpr double kRelativeSignalFloor = 1e-12;

bool valid_rate(double fs) {
  return std::isfinite(fs) && fs > 0.0;
}

// Max |x| over x[0..n), or NaN when any sample is not finite.
double finite_abs_max(const double* x, std::size_t n) {
  double m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return kNaN;
    m = std::max(m, std::abs(x[i]));
  }
  return m;
}

}  // namespace

SpectralAnalyzer::SpectralAnalyzer(const AnalysisConfig& config)
    : config_(config), fft_(config.max_samples) {
  spectrum_.reserve(config.max_samples / 2 + 1);
}

SpectralPeak SpectralAnalyzer::peak(const double* x, std::size_t n, double sample_rate_hz) {
  SpectralPeak result;
  if (x == nullptr || n < kMinSamples || n > config_.max_samples || !valid_rate(sample_rate_hz)) {
    return result;
  }
  const double scale = finite_abs_max(x, n);
  if (!std::isfinite(scale)) return result;

  const double window_sum = fft_.hann_spectrum(x, n, spectrum_);
  const double bin_hz = sample_rate_hz / static_cast<double>(n);
  const std::size_t half = n / 2;

  // Candidate bins: f_k >= min_frequency_hz, excluding DC and the last (Nyquist) bin so that
  // both neighbours exist. Only local maxima qualify, so the skirt of a strong component
  // just below the band edge is not mistaken for a peak inside it.
  double lo = std::ceil(config_.min_frequency_hz / bin_hz - 1e-9);
  if (!(lo >= 1.0)) lo = 1.0;  // also catches a NaN threshold
  if (lo > static_cast<double>(half)) return result;
  const auto k_lo = static_cast<std::size_t>(lo);
  std::size_t k_best = 0;
  double mag_best = -1.0;
  for (std::size_t k = k_lo; k < half; ++k) {
    const double m = std::abs(spectrum_[k]);
    if (m > mag_best && m >= std::abs(spectrum_[k - 1]) && m >= std::abs(spectrum_[k + 1])) {
      mag_best = m;
      k_best = k;
    }
  }
  if (k_best == 0 || !(mag_best > 0.0)) return result;

  const InterpolatedPeak ip =
      interpolate_hann_peak(std::abs(spectrum_[k_best - 1]), mag_best,
                            std::abs(spectrum_[k_best + 1]), k_best, window_sum);
  if (!(ip.amplitude > kRelativeSignalFloor * scale) || !(ip.bin > 0.0)) return result;

  const double f = ip.bin * bin_hz;
  const double a = ip.amplitude;
  const double v = a / (2.0 * std::numbers::pi * f);  // eq. (31), m/s (velocity amplitude)
  const double s = v / (std::numbers::pi * f);        // eq. (32), m (peak-to-peak displacement)
  result.a_max = a;
  result.f_max_hz = f;
  result.v_max_mm_s = v * 1e3;
  result.s_max_um = s * 1e6;
  return result;
}

AxisStatistics SpectralAnalyzer::axis_statistics(const double* x, std::size_t n_time,
                                                 std::size_t n_fft, double sample_rate_hz) {
  AxisStatistics st;
  if (x == nullptr) return st;

  // ---- Time domain over x[0..n_time): two passes (mean, then central moments). ----
  if (n_time >= kMinSamples && n_time <= config_.max_samples) {
    const double scale = finite_abs_max(x, n_time);
    if (std::isfinite(scale)) {
      const double n = static_cast<double>(n_time);
      double sum = 0.0;
      for (std::size_t i = 0; i < n_time; ++i) sum += x[i];
      double mean = sum / n;
      double corr = 0.0;  // one refinement step: exact mean for a constant input
      for (std::size_t i = 0; i < n_time; ++i) corr += x[i] - mean;
      mean += corr / n;
      double m2 = 0.0;
      double m4 = 0.0;
      double peak_abs = 0.0;
      for (std::size_t i = 0; i < n_time; ++i) {
        const double d = x[i] - mean;
        const double d2 = d * d;
        m2 += d2;
        m4 += d2 * d2;
        peak_abs = std::max(peak_abs, std::abs(d));
      }
      const double ss = m2;
      m2 /= n;
      m4 /= n;
      const double rms = std::sqrt(m2);
      st.dc = mean;
      st.std_dev = std::sqrt(ss / (n - 1.0));  // sample standard deviation (n − 1)
      st.rms_acc = rms;                        // population RMS of the mean-free signal
      st.peak_acc = peak_abs;
      if (rms > kRelativeSignalFloor * scale && rms > 0.0) {
        st.crest_factor = peak_abs / rms;
        st.kurtosis = m4 / (m2 * m2);
      }
    }
  }

  // ---- ISO 10816 band RMS velocity from the Hann spectrum of x[0..n_fft). ----
  //
  // Parseval with the Hann power normalisation: for y = (x − x̄)·w,
  //   mean square of x ≈ Σ_n y_n² / Σ_n w_n² = (1 / (N Σw²)) Σ_{k=0}^{N−1} |Y_k|²,
  // folded to the one-sided bins 0..N/2 (×2 except DC and Nyquist). Each bin is integrated to
  // velocity by V_k = Y_k / (2π f_k), f_k = k·fs/N, and only f_k ∈ [f_lo, min(f_hi, fs/2)]
  // is summed.
  //
  // Residual bias for a pure sine at f0 (in bins): the Hann main lobe spreads the sine's energy
  // over ≈ ±2 bins around f0 with spectral variance Var_lobe = ∫|w'|²/(4π²∫w²) = 1/3 bin²
  // (exactly, for the sampled spectrum too: the first moment vanishes and Poisson summation
  // leaves no aliased term because w has length N). Weighting each bin by 1/f_k² instead of
  // 1/f0², E[1/f²] ≈ (1/f0²)(1 + 3·Var_lobe/f0²), so the mean square is biased high by
  // 3·Var_lobe/f0² = 1/f0² and the RMS by ≈ 1/(2 f0²): +0.42 % / +0.21 % at 15.37 bins
  // (15.37 Hz with 1 Hz bins), +0.04 % / +0.02 % at 47.8 bins. The next term, 5·E[ε⁴]/f0⁴ with
  // E[ε⁴] = 1/3 bin⁴, is < 0.01 % above 10 bins. The unit tests check the measured error
  // against this estimate.
  if (n_fft >= kMinSamples && n_fft <= config_.max_samples && valid_rate(sample_rate_hz) &&
      std::isfinite(finite_abs_max(x, n_fft))) {
    (void)fft_.hann_spectrum(x, n_fft, spectrum_);
    const double power = fft_.window_power_sum(n_fft);
    const double bin_hz = sample_rate_hz / static_cast<double>(n_fft);
    const std::size_t half = n_fft / 2;
    const bool even = (n_fft % 2) == 0;
    const double f_hi = std::min(config_.iso_band_high_hz, 0.5 * sample_rate_hz);
    double lo = std::ceil(config_.iso_band_low_hz / bin_hz - 1e-9);
    if (!(lo >= 1.0)) lo = 1.0;
    const double hi = std::floor(f_hi / bin_hz + 1e-9);
    if (lo <= hi && hi >= 1.0 && std::isfinite(power) && power > 0.0) {
      const auto k_lo = static_cast<std::size_t>(lo);
      const auto k_hi = std::min(static_cast<std::size_t>(hi), half);
      double acc = 0.0;
      for (std::size_t k = k_lo; k <= k_hi; ++k) {
        const double w = 2.0 * std::numbers::pi * static_cast<double>(k) * bin_hz;
        const double fold = (even && k == half) ? 1.0 : 2.0;
        acc += fold * std::norm(spectrum_[k]) / (w * w);
      }
      const double mean_square = acc / (static_cast<double>(n_fft) * power);
      st.iso_velocity_rms_mm_s = std::sqrt(mean_square) * 1e3;
    }
  }
  return st;
}

}  // namespace orbitmon::core
