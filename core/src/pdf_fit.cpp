#include "orbitmon/core/pdf_fit.hpp"

// Numerics of the model CDF (budget 1e-5 absolute, ≈ 2e-6 achieved against brute-force
// integration over σ/R = 0.01..10; the histogram's Poisson noise is ~1e-3 per bin at n ≈ 2000):
//
//   CDF(μ + a) for a ≥ 0; a < 0 by symmetry, CDF(μ - a) = 1 - CDF(μ + a).  r = σ/R.
//
//   σ = 0            pure arcsine ½ + asin(a/R)/π.      R = 0: pure Gaussian Φ(a/σ).
//   r ≥ 0.15         series, exact for this model (average of the Taylor series of
//                    Φ(z - ρ cos θ) over θ, E cos^2m θ = C(2m,m)/4^m):
//                    CDF = Φ(z) - φ(z) Σ_m (ρ/2)^(2m)/(m!)² He_(2m-1)(z),  z = a/σ, ρ = R/σ.
//                    Terms until Cramér's bound |He_n φ| ≤ 0.4334 √(n!) on the next term is
//                    < 1e-8: 8 terms at r = 1, 25 at r = 0.3, 71 at r = 0.15 (where the
//                    largest term is ≤ 1e7, so cancellation costs ≤ 1e-8).
//   r < 0.15, interior, δ = R - a ≥ 5σ: asymptotic expansion of ∫F_as(a - s)φ_σ(s)ds,
//                    F_as + σ²/2 F'' + σ⁴/8 F'''' + σ⁶/48 F⁽⁶⁾ (F_as is analytic at distance
//                    δ ≥ 5σ from its branch point; the omitted terms are ≤ 2e-6).
//   r < 0.15, edge, -5σ < δ < 5σ:
//                    CDF = (π - θ_b)/π + (1/π)∫_0^θ_b Φ((a - R cos θ)/σ) dθ, θ_b where the
//                    argument reaches +5 (beyond, Φ = 1 to 3e-7). The integrand is even and
//                    analytic in θ and over the window sweeps at most the Φ-argument range
//                    (-5, 5) whatever r is, so Gauss-Legendre needs a fixed node count:
//                    8/10/12 nodes (positive halves of the 16/20/24-point rules) for an
//                    argument span ≤ 6 / ≤ 8 / ≤ 10, and 16 (of 32) when θ_b > 1.5. The
//                    argument is evaluated as (2R sin²(θ/2) - δ)/σ: no cancellation as θ → 0.
//                    (The node counts are the smallest that keep the brute-force error scan
//                    at its 2e-6 floor.)
//   a ≥ R + 5σ (r < 0.15) or a ≥ R + 8σ (r ≥ 0.15): 1.
//
// Φ inside the quadratures comes from a cubic-Hermite table (step 1/32 on [-8, 8], error
// ≈ 1e-9), so no erfc is evaluated per node; the series runs 8 points in lockstep.
//
// Cost, measured (this machine, -O2, thread CPU time while the machine was shared with other
// builds, n = 2048, 26 bins = 27 CDF points per objective): one objective ≈ 0.75 µs at
// σ/R = 0.03, 1.0-1.3 µs at σ/R = 0.05-0.1, ≈ 2 µs at σ/R = 0.14-0.2 (the worst regime),
// 0.5-0.7 µs for σ ≳ R/2. One fit() takes 55-75 evaluations (110-130 for pure noise, where
// the objective is flat as R → 0): 55-80 µs typically, ≤ 125 µs at σ/R ≈ 0.14; the paper's
// three orbits cost 115-190 µs per frame for p1 + p2.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "orbitmon/core/nelder_mead.hpp"

namespace orbitmon::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInvPi = std::numbers::inv_pi;
constexpr double kInvSqrt2Pi = 0.39894228040143267794;

// Regime boundaries (see the file comment).
constexpr double kHermiteMinSigmaOverR = 0.15;
constexpr double kInteriorSigmas = 5.0;  // Taylor when δ ≥ this many σ
constexpr double kWindowSigmas = 5.0;    // edge window ends where the Φ argument reaches this
constexpr double kWideWindowRad = 1.5;   // θ_b above this: 16 nodes
constexpr double kHermiteTailSigmas = 8.0;
constexpr double kHermiteTermBound = 1e-8;
constexpr int kMaxHermiteTerms = 96;

// Gauss-Legendre nodes on [-1, 1], positive half, ascending; weights sum to 1 (the integrands
// are even, so ∫_0^1 f = Σ w_i f(x_i)). Computed with mpmath at 40 digits.
constexpr std::array<double, 8> kGl16X{
    0.09501250983763744, 0.28160355077925891, 0.45801677765722739, 0.61787624440264375,
    0.75540440835500303, 0.86563120238783174, 0.94457502307323258, 0.98940093499164993};
constexpr std::array<double, 8> kGl16W{
    0.1894506104550685,  0.18260341504492359,  0.16915651939500254,  0.14959598881657673,
    0.12462897125553387, 0.095158511682492785, 0.062253523938647893, 0.027152459411754095};
constexpr std::array<double, 10> kGl20X{
    0.076526521133497334, 0.22778585114164508, 0.37370608871541956, 0.5108670019508271,
    0.63605368072651503,  0.74633190646015079, 0.83911697182221882, 0.91223442825132591,
    0.96397192727791379,  0.99312859918509492};
constexpr std::array<double, 10> kGl20W{
    0.15275338713072585,  0.14917298647260375, 0.14209610931838205,  0.13168863844917663,
    0.11819453196151842,  0.10193011981724044, 0.083276741576704749, 0.062672048334109064,
    0.040601429800386941, 0.017614007139152118};
constexpr std::array<double, 12> kGl24X{
    0.064056892862605626, 0.19111886747361631, 0.31504267969616337, 0.43379350762604514,
    0.54542147138883954,  0.64809365193697557, 0.74012419157855436, 0.82000198597390292,
    0.88641552700440103,  0.93827455200273276, 0.9747285559713095,  0.99518721999702136};
constexpr std::array<double, 12> kGl24W{
    0.12793819534675216,  0.1258374563468283,   0.12167047292780339,  0.1155056680537256,
    0.10744427011596563,  0.097618652104113888, 0.086190161531953276, 0.073346481411080306,
    0.059298584915436781, 0.044277438817419806, 0.028531388628933663, 0.0123412297999872};
constexpr std::array<double, 16> kGl32X{
    0.048307665687738316, 0.14447196158279649, 0.23928736225213707, 0.33186860228212765,
    0.42135127613063535,  0.50689990893222939, 0.58771575724076233, 0.6630442669302152,
    0.73218211874028968,  0.79448379596794241, 0.84936761373256997, 0.89632115576605212,
    0.93490607593773969,  0.96476225558750643, 0.98561151154526834, 0.99726386184948156};
constexpr std::array<double, 16> kGl32W{
    0.096540088514727801, 0.095638720079274859, 0.093844399080804566, 0.091173878695763885,
    0.087652093004403811, 0.083311924226946755, 0.078193895787070306, 0.072345794108848506,
    0.065822222776361847, 0.058684093478535547, 0.050998059262376176, 0.042835898022226681,
    0.034273862913021433, 0.025392065309262059, 0.016274394730905671, 0.0070186100094700966};

double normal_cdf_exact(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

// Φ by cubic Hermite interpolation of exact values and slopes, stored as polynomial
// coefficients per interval. Built once (function-local static: thread-safe, no heap).
class NormalCdfTable {
 public:
  static constexpr double kMax = 8.0;
  static constexpr int kPerUnit = 32;
  static constexpr int kIntervals = 2 * 8 * kPerUnit;

  NormalCdfTable() {
    const double h = 1.0 / kPerUnit;
    for (int i = 0; i < kIntervals; ++i) {
      const double x0 = -kMax + h * i;
      const double x1 = x0 + h;
      const double p0 = normal_cdf_exact(x0);
      const double p1 = normal_cdf_exact(x1);
      const double d0 = h * kInvSqrt2Pi * std::exp(-0.5 * x0 * x0);
      const double d1 = h * kInvSqrt2Pi * std::exp(-0.5 * x1 * x1);
      double* c = &coef_[static_cast<std::size_t>(4 * i)];
      c[0] = p0;
      c[1] = d0;
      c[2] = 3.0 * (p1 - p0) - 2.0 * d0 - d1;
      c[3] = 2.0 * (p0 - p1) + d0 + d1;
    }
  }

  double operator()(double x) const {
    const double u = (x + kMax) * kPerUnit;
    if (!(u > 0.0)) return 0.0;
    if (u >= kIntervals) return 1.0;
    const int i = static_cast<int>(u);
    const double t = u - i;
    const double* c = &coef_[static_cast<std::size_t>(4 * i)];
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
  }

 private:
  std::array<double, static_cast<std::size_t>(4 * kIntervals)> coef_{};
};

const NormalCdfTable& normal_cdf_table() {
  static const NormalCdfTable table;
  return table;
}

// sin y by its Taylor polynomial (coefficients as constants: a division by a literal that is
// not a power of two is not turned into a multiplication). Degree 15 for y ∈ [0, π/2]: relative
// error ≤ 6e-12; degree 9 for y ∈ [0, 0.75]: ≤ 1e-9, which moves a Φ argument of magnitude
// ≤ 10 by ≤ 2e-8.
inline double sin_quadrant(double y) {
  constexpr double c3 = -1.0 / 6.0;
  constexpr double c5 = 1.0 / 120.0;
  constexpr double c7 = -1.0 / 5040.0;
  constexpr double c9 = 1.0 / 362880.0;
  constexpr double c11 = -1.0 / 39916800.0;
  constexpr double c13 = 1.0 / 6227020800.0;
  constexpr double c15 = -1.0 / 1307674368000.0;
  const double y2 = y * y;
  return y + y * y2 * (c3 + y2 * (c5 + y2 * (c7 + y2 * (c9 + y2 * (c11 + y2 * (c13 + y2 * c15))))));
}

inline double sin_small(double y) {
  constexpr double c3 = -1.0 / 6.0;
  constexpr double c5 = 1.0 / 120.0;
  constexpr double c7 = -1.0 / 5040.0;
  constexpr double c9 = 1.0 / 362880.0;
  const double y2 = y * y;
  return y + y * y2 * (c3 + y2 * (c5 + y2 * (c7 + y2 * c9)));
}

// CDF of R cos θ + N(μ, σ²) at any x, with the per-parameter setup done once.
class ModelCdf {
 public:
  ModelCdf(double R, double sigma, double mu) : R_(R), sigma_(sigma), mu_(mu) {
    if (!std::isfinite(R) || !std::isfinite(sigma) || !std::isfinite(mu) || R < 0.0 ||
        sigma < 0.0) {
      kind_ = Kind::invalid;
    } else if (sigma == 0.0) {
      kind_ = R == 0.0 ? Kind::point : Kind::arcsine;
    } else if (R == 0.0) {
      kind_ = Kind::gauss;
    } else if (sigma >= kHermiteMinSigmaOverR * R) {
      kind_ = Kind::hermite;
      setup_hermite();
    } else {
      kind_ = Kind::mixed;
    }
    inv_sigma_ = sigma > 0.0 ? 1.0 / sigma : 0.0;
  }

  double operator()(double x) const {
    if (kind_ == Kind::hermite) {  // one code path: the batched evaluation
      double c = 0.0;
      evaluate(&x, 1, &c);
      return c;
    }
    const double v = x - mu_;
    if (std::isnan(v) || kind_ == Kind::invalid) return std::numeric_limits<double>::quiet_NaN();
    if (v == 0.0) return kind_ == Kind::point ? 1.0 : 0.5;  // right-continuous; symmetry
    return v > 0.0 ? upper(v) : 1.0 - upper(-v);
  }

  // The CDF at x[0..m), m ≤ kBatch. The series is evaluated for kBatch points in lockstep:
  // its Hermite recurrence is a serial chain per point, so interleaving points turns a
  // latency-bound loop into a throughput-bound one (≈ 8x faster).
  static constexpr std::size_t kBatch = 8;
  void evaluate(const double* x, std::size_t m, double* out) const {
    if (kind_ != Kind::hermite) {
      for (std::size_t i = 0; i < m; ++i) out[i] = (*this)(x[i]);
      return;
    }
    std::array<double, kBatch> z{};
    std::array<double, kBatch> he_prev{};  // He_{n-1}
    std::array<double, kBatch> he{};       // He_n, n = 2k - 3 at the top of the loop
    std::array<double, kBatch> sum{};
    for (std::size_t i = 0; i < kBatch; ++i) {
      const double a = i < m ? std::abs(x[i] - mu_) : 0.0;
      z[i] = std::isfinite(a) ? a * inv_sigma_ : 0.0;
      he_prev[i] = 1.0;
      he[i] = z[i];
      sum[i] = hermite_coef_[1] * z[i];
    }
    for (int k = 2; k <= terms_; ++k) {
      const double n = 2.0 * k - 3.0;
      const double c = hermite_coef_[static_cast<std::size_t>(k)];
      for (std::size_t i = 0; i < kBatch; ++i) {
        const double he1 = z[i] * he[i] - n * he_prev[i];
        const double he2 = z[i] * he1 - (n + 1.0) * he[i];
        he_prev[i] = he1;
        he[i] = he2;
        sum[i] += c * he2;
      }
    }
    const NormalCdfTable& phi_table = normal_cdf_table();
    for (std::size_t i = 0; i < m; ++i) {
      const double v = x[i] - mu_;
      double upper_value = 1.0;
      if (std::isnan(v)) {
        out[i] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (std::abs(v) < R_ + kHermiteTailSigmas * sigma_) {
        upper_value = phi_table(z[i]) - kInvSqrt2Pi * std::exp(-0.5 * z[i] * z[i]) * sum[i];
      }
      out[i] = v == 0.0 ? 0.5 : v > 0.0 ? upper_value : 1.0 - upper_value;
    }
  }

 private:
  enum class Kind { invalid, point, arcsine, gauss, hermite, mixed };

  void setup_hermite() {
    const double rho = R_ / sigma_;
    const double q = 0.25 * rho * rho;
    double c = 1.0;
    double bound = 0.4334;  // Cramér: |He_n(z) φ(z)| ≤ 0.4334 √(n!)
    terms_ = 0;
    for (int m = 1; m <= kMaxHermiteTerms; ++m) {
      const double dm = m;
      c *= q / (dm * dm);
      bound *= m == 1 ? q : q * std::sqrt((2.0 * dm - 1.0) * (2.0 * dm - 2.0)) / (dm * dm);
      hermite_coef_[static_cast<std::size_t>(m)] = c;
      terms_ = m;
      if (m >= 2 && bound < kHermiteTermBound) break;
    }
  }

  // CDF(μ + a), a ≥ 0.
  double upper(double a) const {
    switch (kind_) {
      case Kind::point:
        return 1.0;
      case Kind::arcsine:
        return a >= R_ ? 1.0 : 0.5 + std::asin(a / R_) * kInvPi;
      case Kind::gauss:
        return normal_cdf_exact(a * inv_sigma_);
      case Kind::hermite:  // evaluated by evaluate() only
      case Kind::invalid:
        break;
      case Kind::mixed: {
        const double delta = R_ - a;
        if (delta >= kInteriorSigmas * sigma_) return interior(a, delta);
        if (delta <= -kWindowSigmas * sigma_) return 1.0;
        return edge(delta);
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  // δ = R - a ≥ 5σ. F_as(a) + σ²/2 F'' + σ⁴/8 F'''' + σ⁶/48 F⁽⁶⁾ in w = a/R, q = 1 - w²,
  // u = r²/q: the corrections are (w/√q)[u/2 + u²/8 (9 + 6w²)/q + u³/48 (225 + 600w² + 120w⁴)/q²].
  double interior(double a, double delta) const {
    const double w = a / R_;
    const double q = (delta / R_) * (1.0 + w);
    const double iq = 1.0 / q;
    const double r = sigma_ / R_;
    const double u = r * r * iq;
    const double w2 = w * w;
    const double corr =
        w * std::sqrt(iq) *
        (u * (0.5 + u * iq *
                        ((9.0 + 6.0 * w2) / 8.0 +
                         u * iq * (225.0 + w2 * (600.0 + 120.0 * w2)) * (1.0 / 48.0))));
    return 0.5 + (std::asin(w) + corr) * kInvPi;
  }

  // Σ w_i Φ((2R sin²(θ_b x_i / 2) - δ)/σ) in two passes: the arguments (pure arithmetic,
  // vectorises), then the table look-ups.
  template <std::size_t K, class Sine>
  double window_sum(const std::array<double, K>& xs, const std::array<double, K>& ws, Sine sine,
                    double half, double delta) const {
    std::array<double, K> arg;
    for (std::size_t i = 0; i < K; ++i) {
      const double s = sine(half * xs[i]);
      arg[i] = (2.0 * R_ * s * s - delta) * inv_sigma_;
    }
    const NormalCdfTable& phi = normal_cdf_table();
    double sum = 0.0;
    for (std::size_t i = 0; i < K; ++i) sum += ws[i] * phi(arg[i]);
    return sum;
  }

  // -5σ < δ < 5σ: window quadrature in θ.
  double edge(double delta) const {
    const double wb = (delta + kWindowSigmas * sigma_) / R_;  // 1 - cos θ_b
    const double theta_b = wb >= 2.0 ? kPi : 2.0 * std::asin(std::sqrt(0.5 * wb));
    const double half = 0.5 * theta_b;
    // Span of the Φ argument over the window, δ/σ + 5 ∈ (0, 10): a short sigmoid segment
    // needs fewer nodes (the node counts keep the brute-force error scan at its floor).
    const double span = wb * R_ * inv_sigma_;
    double sum = 0.0;
    if (theta_b > kWideWindowRad) {
      sum = window_sum(kGl32X, kGl32W, sin_quadrant, half, delta);
    } else if (span <= 6.0) {
      sum = window_sum(kGl16X, kGl16W, sin_small, half, delta);
    } else if (span <= 8.0) {
      sum = window_sum(kGl20X, kGl20W, sin_small, half, delta);
    } else {
      sum = window_sum(kGl24X, kGl24W, sin_small, half, delta);
    }
    return (kPi - theta_b + theta_b * sum) * kInvPi;
  }

  double R_;
  double sigma_;
  double mu_;
  double inv_sigma_ = 0.0;
  Kind kind_ = Kind::invalid;
  int terms_ = 0;
  std::array<double, kMaxHermiteTerms + 1> hermite_coef_{};
};

}  // namespace

double arcsine_gauss_cdf(double x, double R, double sigma, double mu) {
  return ModelCdf(R, sigma, mu)(x);
}

PdfFitter::PdfFitter(const AnalysisConfig& config)
    : config_(config), counts_(std::max<std::size_t>(config.pdf_bins, 64)) {
  (void)normal_cdf_table();  // build the table now, not inside the first frame
}

std::size_t PdfFitter::automatic_bins(std::size_t n) {
  const auto rice = static_cast<std::size_t>(std::ceil(2.0 * std::cbrt(static_cast<double>(n))));
  return std::clamp<std::size_t>(rice, 16, 64);
}

double PdfFitter::residual(double R, double sigma, double mu) const {
  if (bins_ == 0) return kNaN;
  const ModelCdf cdf(std::abs(R), std::abs(sigma), mu);
  const double width = (hi_ - lo_) / static_cast<double>(bins_);
  // Edges e_0 = lo .. e_bins = hi in chunks; P_model,j = CDF(e_(j+1)) - CDF(e_j).
  std::array<double, ModelCdf::kBatch> edge{};
  std::array<double, ModelCdf::kBatch> c{};
  double prev = 0.0;
  double l1 = 0.0;
  for (std::size_t first = 0; first <= bins_; first += ModelCdf::kBatch) {
    const std::size_t m = std::min(ModelCdf::kBatch, bins_ + 1 - first);
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t j = first + i;
      edge[i] = j == bins_ ? hi_ : lo_ + width * static_cast<double>(j);
    }
    cdf.evaluate(edge.data(), m, c.data());
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t j = first + i;
      // j = 0: the model mass below the histogram.
      l1 += j == 0 ? c[i] : std::abs(c[i] - prev - counts_[j - 1]);
      prev = c[i];
    }
  }
  return l1 + (1.0 - prev);  // model mass above
}

PdfFit PdfFitter::fit(const double* x, std::size_t n) {
  PdfFit out;
  bins_ = 0;
  lo_ = kNaN;
  hi_ = kNaN;
  evaluations_ = 0;
  if (x == nullptr || n < kMinSamples || n > config_.max_samples) return out;

  double sum = 0.0;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return out;
    sum += x[i];
    lo = std::min(lo, x[i]);
    hi = std::max(hi, x[i]);
  }
  const double dn = static_cast<double>(n);
  const double mean = sum / dn;
  double m2 = 0.0;
  double m4 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d2 = (x[i] - mean) * (x[i] - mean);
    m2 += d2;
    m4 += d2 * d2;
  }
  m2 /= dn;
  m4 /= dn;
  if (!(hi > lo) || !(m2 > 0.0) || !std::isfinite(m4)) return out;

  // Histogram over [lo, hi]; the maximum falls into the last bin.
  const std::size_t bins =
      config_.pdf_bins != 0 ? std::max<std::size_t>(config_.pdf_bins, 4) : automatic_bins(n);
  std::fill(counts_.begin(), counts_.begin() + static_cast<std::ptrdiff_t>(bins), 0.0);
  const double inv_width = static_cast<double>(bins) / (hi - lo);
  for (std::size_t i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>((x[i] - lo) * inv_width);
    counts_[std::min(j, bins - 1)] += 1.0;
  }
  for (std::size_t j = 0; j < bins; ++j) counts_[j] /= dn;
  bins_ = bins;
  lo_ = lo;
  hi_ = hi;

  // Moment start. Var = R²/2 + σ² and μ4 = 3R⁴/8 + 3R²σ² + 3σ⁴ give, with A = R²/2,
  // μ4 = 3 Var² - 1.5 A², so A = √((3 Var² - μ4)/1.5). No real solution (kurtosis ≥ 3:
  // no sine visible) → A = 0; A is capped so that σ0 ≥ 0.05 √Var (kurtosis at the arcsine
  // value 1.5 or below, where the sample moments cannot resolve a small σ).
  const double scale = std::sqrt(m2);
  const double disc = (3.0 * m2 * m2 - m4) / 1.5;
  double A = disc > 0.0 ? std::sqrt(disc) : 0.0;
  A = std::min(A, (1.0 - 0.05 * 0.05) * m2);
  const double R0 = std::sqrt(2.0 * A);
  const double sigma0 = std::sqrt(m2 - A);

  // Optimise (R, σ, μ) directly; residual() takes |R|, |σ|, so the simplex may cross zero
  // freely (a reflection of the constraint) and R → 0 (pure noise) is reachable.
  // Tolerances: the L1 changes by up to 2/n when one sample changes bin, so resolving it to
  // 0.3/n is below anything the data can tell apart (Monte Carlo: tightening to 0.1/n or the
  // simplex to 1e-4 sd leaves the spread of R unchanged, at 25 % more evaluations); the simplex
  // must also be within 1e-3 of the sample sd in every coordinate, several times below the
  // statistical spread of R (≥ 0.25 % of R at n = 2048).
  NelderMeadOptions<3> options;
  options.max_evaluations = config_.pdf_max_evaluations;
  options.x_tolerance = {1e-3 * scale, 1e-3 * scale, 1e-3 * scale};
  options.f_tolerance = 0.3 / dn;
  const std::array<double, 3> start{R0, sigma0, mean};
  const std::array<double, 3> step{0.1 * scale, 0.5 * sigma0, 0.05 * scale};
  const NelderMeadResult<3> best =
      nelder_mead([this](const std::array<double, 3>& p) { return residual(p[0], p[1], p[2]); },
                  start, step, options);
  evaluations_ = best.evaluations;

  const double R = std::abs(best.x[0]);
  const double sigma = std::abs(best.x[1]);
  const double mu = best.x[2];
  if (!std::isfinite(R) || !std::isfinite(sigma) || !std::isfinite(mu) || !std::isfinite(best.f)) {
    return out;
  }
  out.valid = true;
  out.amplitude_R = R;
  out.sigma = sigma;
  out.mu = mu;
  out.l1_residual = best.f;
  out.identifiable = R > 0.0 && sigma <= config_.pdf_identifiability_sigma_over_R * R;
  return out;
}

}  // namespace orbitmon::core
