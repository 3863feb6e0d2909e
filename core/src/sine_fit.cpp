#include "orbitmon/core/sine_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <numbers>

namespace orbitmon::core {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Sums over the frame of the basis [1, cos ωt, sin ωt] against itself and against each axis,
// with centred t: everything the VP functional (18) and the linear solution (15) need.
struct ProjectionSums {
  Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();  // FᵀF
  std::array<Eigen::Vector3d, kAxes> rhs{};        // Fᵀ y_i
};

// cos/sin(ω t_k) by a rotation recurrence instead of N calls to sincos: O(1e-13) drift over
// 10⁴ samples, far below the noise.
template <typename Visit>
void for_each_phase(Eigen::Index n, double omega, double t0, Visit&& visit) {
  const double step_c = std::cos(omega);
  const double step_s = std::sin(omega);
  double c = std::cos(-omega * t0);
  double s = std::sin(-omega * t0);
  for (Eigen::Index k = 0; k < n; ++k) {
    visit(k, c, s);
    const double cn = c * step_c - s * step_s;
    s = s * step_c + c * step_s;
    c = cn;
  }
}

}  // namespace

SineFitter::SineFitter(const AnalysisConfig& config) : config_(config), fft_(config.max_samples) {
  spectrum_.reserve(config.max_samples / 2 + 1);
  power_.reserve(config.max_samples / 2 + 1);
}

double SineFitter::projection_functional(double omega) const {
  const Samples& y = *samples_;
  Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();
  std::array<Eigen::Vector3d, kAxes> rhs{};
  for (auto& r : rhs) r.setZero();
  std::array<double, kAxes> mean = mean_;
  std::array<bool, kAxes> active = active_;
  double sc = 0, ss = 0, scc = 0, scs = 0, sss = 0;
  for_each_phase(n_, omega, t0_, [&](Eigen::Index k, double c, double s) {
    sc += c;
    ss += s;
    scc += c * c;
    scs += c * s;
    sss += s * s;
    for (int a = 0; a < kAxes; ++a) {
      if (!active[a]) continue;
      const double v = y(a, k) - mean[a];
      rhs[a][1] += v * c;
      rhs[a][2] += v * s;
    }
  });
  gram << static_cast<double>(n_), sc, ss, sc, scc, scs, ss, scs, sss;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(gram);
  // ‖P⊥ y‖² = ‖y‖² − bᵀ G⁻¹ b; ‖y‖² does not depend on ω, so only the projected part matters.
  double projected = 0.0;
  for (int a = 0; a < kAxes; ++a) {
    if (!active[a]) continue;
    projected += weight_[a] * rhs[a].dot(ldlt.solve(rhs[a]));
  }
  return -projected;
}

double SineFitter::dft_start_omega(double sample_rate_hz) {
  const auto n = static_cast<std::size_t>(n_);
  power_.assign(n / 2 + 1, 0.0);
  double window_sum = 0.0;
  for (int a = 0; a < kAxes; ++a) {
    if (!active_[a]) continue;
    window_sum = fft_.hann_spectrum(samples_->row(a).data(), n, spectrum_);
    for (std::size_t k = 0; k < power_.size(); ++k) power_[k] += std::norm(spectrum_[k]);
  }
  // Skip DC and the Hann main lobe around it, and anything below the lowest frequency searched.
  const double bin_hz = sample_rate_hz / static_cast<double>(n);
  const auto k_min = std::max<std::size_t>(
      2, static_cast<std::size_t>(std::ceil(config_.min_frequency_hz / bin_hz)));
  const std::size_t k_max = power_.size() - 2;
  if (k_min > k_max) return kNaN;
  std::size_t k_peak = k_min;
  for (std::size_t k = k_min; k <= k_max; ++k) {
    if (power_[k] > power_[k_peak]) k_peak = k;
  }
  if (!(power_[k_peak] > 0.0)) return kNaN;
  // The square root of the summed power is Σ-amplitude times the window response, so the
  // single-sinusoid Hann interpolation applies to it unchanged.
  const InterpolatedPeak peak =
      interpolate_hann_peak(std::sqrt(power_[k_peak - 1]), std::sqrt(power_[k_peak]),
                            std::sqrt(power_[k_peak + 1]), k_peak, window_sum);
  return kTwoPi * peak.bin / static_cast<double>(n);
}

SineFit SineFitter::fit(const Samples& samples, double sample_rate_hz,
                        const std::array<bool, kAxes>& active) {
  SineFit out;
  samples_ = &samples;
  n_ = samples.cols();
  active_ = active;
  t0_ = 0.5 * static_cast<double>(n_ - 1);
  if (n_ < 16 || !(sample_rate_hz > 0.0) ||
      std::none_of(active.begin(), active.end(), [](bool b) { return b; })) {
    return out;
  }
  for (int a = 0; a < kAxes; ++a) {
    mean_[a] = samples.row(a).mean();
    weight_[a] = 1.0;
  }

  const double omega0 = dft_start_omega(sample_rate_hz);
  if (!std::isfinite(omega0)) return out;

  // Minimise (18) within ±½ bin of the interpolated-DFT start: the functional has local minima
  // about one bin apart, so the bracket must not be wider. The variable is the offset in bins.
  const double bin_rad = kTwoPi / static_cast<double>(n_);
  const int bits = std::clamp(static_cast<int>(1.0 - std::log2(config_.vp_tolerance_bins)), 8, 50);
  auto minimise = [&](double centre, double half_width_bins) {
    std::uintmax_t max_iter = 200;
    const auto r = boost::math::tools::brent_find_minima(
        [&](double d) { return projection_functional(centre + d * bin_rad); }, -half_width_bins,
        half_width_bins, bits, max_iter);
    return centre + r.first * bin_rad;
  };
  double omega = minimise(omega0, 0.5);

  // Per-axis linear solution at ω over all three axes, residuals, and σ̂ (eq. 21, squared).
  auto solve_all = [&](double w, std::array<Eigen::Vector3d, kAxes>& coef,
                       std::array<double, kAxes>& rss, Eigen::Matrix3d& gram_inv) {
    Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();
    std::array<Eigen::Vector3d, kAxes> rhs{};
    for (auto& r : rhs) r.setZero();
    std::array<double, kAxes> yy{};
    for_each_phase(n_, w, t0_, [&](Eigen::Index k, double c, double s) {
      const Eigen::Vector3d f(1.0, c, s);
      gram.noalias() += f * f.transpose();
      for (int a = 0; a < kAxes; ++a) {
        const double v = samples(a, k) - mean_[a];
        rhs[a] += v * f;
        yy[a] += v * v;
      }
    });
    gram_inv = gram.inverse();
    for (int a = 0; a < kAxes; ++a) {
      coef[a] = gram_inv * rhs[a];
      rss[a] = std::max(yy[a] - rhs[a].dot(coef[a]), 0.0);
    }
  };

  std::array<Eigen::Vector3d, kAxes> coef{};
  std::array<double, kAxes> rss{};
  Eigen::Matrix3d gram_inv;
  solve_all(omega, coef, rss, gram_inv);
  const double dof = static_cast<double>(n_) - 4.0;  // d, a_c, a_s and the shared ω
  std::array<double, kAxes> var{};
  for (int a = 0; a < kAxes; ++a) var[a] = rss[a] / dof;

  // With unequal noise the maximum-likelihood functional weights each axis by 1/σ_i²; refine
  // in a narrow bracket when the active axes' noise differs materially.
  double vmin = INFINITY, vmax = 0.0;
  for (int a = 0; a < kAxes; ++a) {
    if (!active_[a]) continue;
    vmin = std::min(vmin, var[a]);
    vmax = std::max(vmax, var[a]);
  }
  if (vmin > 0.0 && vmax > 1.44 * vmin) {
    for (int a = 0; a < kAxes; ++a) weight_[a] = active_[a] ? 1.0 / var[a] : 0.0;
    omega = minimise(omega, 0.05);
    solve_all(omega, coef, rss, gram_inv);
    for (int a = 0; a < kAxes; ++a) var[a] = rss[a] / dof;
  }

  // Frequency variance, eq. (19)-(21) extended to ω: for axis i the Jacobian of the model in ω
  // is j_i = t ⊙ (−a_c sin ωt + a_s cos ωt), and its information is g_i = j_iᵀ P⊥ j_i. For the
  // weighted sum of functionals the sandwich gives var = Σ w_i² σ_i² g_i / (Σ w_i g_i)².
  // Sums of t·f and t²·ff (f = [1, c, s]) give j_iᵀ j_i and Fᵀ j_i for every axis at once.
  Eigen::Matrix3d tff = Eigen::Matrix3d::Zero();   // Σ t f fᵀ
  Eigen::Matrix3d t2ff = Eigen::Matrix3d::Zero();  // Σ t² f fᵀ
  for_each_phase(n_, omega, t0_, [&](Eigen::Index k, double c, double s) {
    const double t = static_cast<double>(k) - t0_;
    const Eigen::Vector3d f(1.0, c, s);
    const Eigen::Matrix3d ff = f * f.transpose();
    tff.noalias() += t * ff;
    t2ff.noalias() += (t * t) * ff;
  });
  double num = 0.0, den = 0.0;
  for (int a = 0; a < kAxes; ++a) {
    // j = t (a_s c − a_c s) = t · fᵀ q with q = [0, a_s, −a_c].
    const Eigen::Vector3d q(0.0, coef[a][2], -coef[a][1]);
    const double jj = q.dot(t2ff * q);
    const Eigen::Vector3d fj = tff * q;
    const double g = std::max(jj - fj.dot(gram_inv * fj), 0.0);
    if (active_[a]) {
      num += weight_[a] * weight_[a] * var[a] * g;
      den += weight_[a] * g;
    }
    AxisSine& ax = out.axis[a];
    ax.offset = mean_[a] + coef[a][0];
    ax.a_cos = coef[a][1];
    ax.a_sin = coef[a][2];
    ax.amplitude = std::hypot(ax.a_cos, ax.a_sin);
    ax.phase_rad = std::atan2(-ax.a_sin, ax.a_cos);
    ax.residual_std = std::sqrt(var[a]);
    ax.coef_cov = var[a] * gram_inv;
    if (ax.amplitude > 0.0) {
      const Eigen::Vector2d grad(ax.a_cos / ax.amplitude, ax.a_sin / ax.amplitude);
      ax.amplitude_std = std::sqrt(grad.dot(ax.coef_cov.bottomRightCorner<2, 2>() * grad));
    }
  }
  if (!(den > 0.0)) return out;
  const double var_omega = num / (den * den);  // rad²/sample²
  const double to_hz = sample_rate_hz / kTwoPi;
  out.frequency_hz = omega * to_hz;
  out.frequency_std_hz = std::sqrt(var_omega) * to_hz;
  out.valid = out.frequency_hz > 0.0;
  return out;
}

AxisSine SineFitter::fit_linear(const Eigen::VectorXd& t, const Eigen::VectorXd& y, double omega,
                                int n_df) {
  const Eigen::Index n = t.size();
  Eigen::MatrixXd f(n, 3);
  f.col(0).setOnes();
  f.col(1) = (omega * t.array()).cos().matrix();
  f.col(2) = (omega * t.array()).sin().matrix();
  const Eigen::Matrix3d gram_inv = (f.transpose() * f).inverse();
  const Eigen::Vector3d c = gram_inv * (f.transpose() * y);
  const double rss = (y - f * c).squaredNorm();
  const double var = rss / static_cast<double>(n - n_df);
  AxisSine ax;
  ax.offset = c[0];
  ax.a_cos = c[1];
  ax.a_sin = c[2];
  ax.amplitude = std::hypot(c[1], c[2]);
  ax.phase_rad = std::atan2(-c[2], c[1]);
  ax.residual_std = std::sqrt(var);
  ax.coef_cov = var * gram_inv;  // eq. (20): σ² F⁺F⁺ᵀ = σ² (FᵀF)⁻¹
  return ax;
}

}  // namespace orbitmon::core
