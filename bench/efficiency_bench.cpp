// Statistical efficiency of the variable-projection sine fit: RMSE of frequency and amplitude
// against the Cramér-Rao bound (DESIGN.md §5) over SNR = A²/(2σ²) from −10 to 40 dB, for a
// single-axis sine and for a two-axis elliptical orbit, with a plain FFT-peak estimator beside
// it for contrast. Reports only; it never fails on a result.
//
//   efficiency_bench [--markdown] [--draws N]   (default 4000 draws per SNR and case)

#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "orbitmon/core/analysis_config.hpp"
#include "orbitmon/core/fft.hpp"
#include "orbitmon/core/frame.hpp"
#include "orbitmon/core/sine_fit.hpp"
#include "synthetic.hpp"

namespace {

using orbitmon::core::kAxes;
namespace core = orbitmon::core;
namespace ts = orbitmon::testing;

constexpr double kFrequencyHz = 15.37;  // 15.37 bins: off-bin on purpose
constexpr double kSampleRateHz = 2048.0;
constexpr Eigen::Index kSamples = 2048;
constexpr double kNoiseStd = 1.0;
constexpr double kGoalRatio = 1.05;
constexpr double kGoalFromSnrDb = 0.0;

struct Scenario {
  const char* name;
  std::array<bool, kAxes> active;
  double minor_over_major;  // semi-minor / semi-major of the orbit (0: a single-axis sine)
  double phi_g_deg;         // major axis from +x towards +y
};

// (a) one active axis: the whole motion along x. (b) the paper's elliptical orbit
// (34 / 21.5 m/s²) at 30° in the x-y plane, so both x and y carry signal.
constexpr std::array<Scenario, 2> kScenarios{{
    {"single-axis", {true, false, false}, 0.0, 0.0},
    {"orbit-xy", {true, true, false}, 21.5 / 34.0, 30.0},
}};

struct Row {
  const char* scenario = "";
  double snr_db = 0.0;
  double crlb_f = 0.0;  // √CRLB of the frequency, Hz
  double crlb_a = 0.0;  // √CRLB of each axis amplitude, √(2σ²/N)
  double rmse_f = 0.0;
  double bias_f = 0.0;
  double rmse_a = 0.0;  // pooled over the active axes
  double bias_a = 0.0;
  double mean_std_f = 0.0;  // mean of the fit's own frequency σ
  double fft_rmse_f = 0.0;
  double fft_rmse_a = 0.0;
  int outliers = 0;  // |f̂ − f| > ½ bin
  int invalid = 0;   // fits that reported !valid (left out of the statistics)
  int draws = 0;

  [[nodiscard]] double ratio_f() const { return rmse_f / crlb_f; }
  [[nodiscard]] double ratio_a() const { return rmse_a / crlb_a; }
  [[nodiscard]] bool goal_applies() const { return snr_db >= kGoalFromSnrDb; }
  [[nodiscard]] bool goal_met() const {
    return ratio_f() <= kGoalRatio && ratio_a() <= kGoalRatio && invalid == 0;
  }
};

ts::OrbitTruth make_truth(const Scenario& sc, double snr_db) {
  ts::OrbitTruth t = ts::elliptical_orbit();
  t.samples = kSamples;
  t.sample_rate_hz = kSampleRateHz;
  t.frequency_hz = kFrequencyHz;
  t.noise_std = Eigen::Vector3d::Constant(kNoiseStd);
  // SNR = A²/(2σ²) with A the semi-major axis (the single-axis amplitude in case a).
  const double snr = std::pow(10.0, snr_db / 10.0);
  t.semi_major = std::sqrt(2.0 * snr) * kNoiseStd;
  t.semi_minor = sc.minor_over_major * t.semi_major;
  t.phi_g_deg = sc.phi_g_deg;
  return t;
}

// True per-axis amplitude of A1 cos θ u + A2 sin θ v.
std::array<double, kAxes> true_axis_amplitudes(const ts::OrbitTruth& t) {
  const Eigen::Vector3d u = ts::major_axis(t);
  const Eigen::Vector3d v = ts::minor_axis(t);
  std::array<double, kAxes> a{};
  for (int i = 0; i < kAxes; ++i) a[i] = std::hypot(t.semi_major * u[i], t.semi_minor * v[i]);
  return a;
}

// Rectangular-window FFT peak over the active axes: frequency = bin of the summed power
// maximum (bins ≥ 2 Hz, as the fitter searches), amplitude = 2|X_i[k]|/N per axis.
class FftPeak {
 public:
  explicit FftPeak(std::size_t n) : fft_(n) {}

  void estimate(const core::Samples& y, double fs, const std::array<bool, kAxes>& active,
                double& freq_hz, std::array<double, kAxes>& amplitude) {
    const auto n = static_cast<std::size_t>(y.cols());
    power_.assign(n / 2 + 1, 0.0);
    for (int a = 0; a < kAxes; ++a) {
      if (!active[a]) continue;
      fft_.spectrum(y.row(a).data(), n, spectra_[a]);
      for (std::size_t k = 0; k < power_.size(); ++k) power_[k] += std::norm(spectra_[a][k]);
    }
    const double bin_hz = fs / static_cast<double>(n);
    const auto k_min = static_cast<std::size_t>(std::ceil(2.0 / bin_hz));
    std::size_t k_peak = k_min;
    for (std::size_t k = k_min; k < power_.size(); ++k) {
      if (power_[k] > power_[k_peak]) k_peak = k;
    }
    freq_hz = static_cast<double>(k_peak) * bin_hz;
    for (int a = 0; a < kAxes; ++a) {
      amplitude[a] =
          active[a] ? 2.0 * std::abs(spectra_[a][k_peak]) / static_cast<double>(n) : core::kNaN;
    }
  }

 private:
  core::RealFft fft_;
  std::array<std::vector<std::complex<double>>, kAxes> spectra_;
  std::vector<double> power_;
};

Row run(const Scenario& sc, std::size_t scenario_index, std::size_t snr_index, double snr_db,
        int draws) {
  const ts::OrbitTruth truth = make_truth(sc, snr_db);
  const std::array<double, kAxes> amp_true = true_axis_amplitudes(truth);
  Row row;
  row.scenario = sc.name;
  row.snr_db = snr_db;
  row.draws = draws;
  row.crlb_f = ts::frequency_crlb_std_hz(truth);
  row.crlb_a = std::sqrt(2.0 * kNoiseStd * kNoiseStd / static_cast<double>(truth.samples));

  core::AnalysisConfig config;
  core::SineFitter fitter(config);
  FftPeak fft_peak(static_cast<std::size_t>(truth.samples));
  // Fixed seed per (scenario, SNR): every run of the benchmark sees the same noise.
  std::mt19937_64 rng(0x0b17'0000ULL + 100 * scenario_index + snr_index);
  core::Frame frame;
  const double half_bin_hz = 0.5 * truth.sample_rate_hz / static_cast<double>(truth.samples);

  double sf = 0.0, sf2 = 0.0, sa = 0.0, sa2 = 0.0, sstd = 0.0, ff2 = 0.0, fa2 = 0.0;
  int n_valid = 0, n_amp = 0, n_fft_amp = 0;
  for (int d = 0; d < draws; ++d) {
    ts::fill_frame(truth, rng, frame);
    const core::SineFit fit = fitter.fit(frame.samples, frame.sample_rate_hz, sc.active);
    if (fit.valid) {
      ++n_valid;
      const double ef = fit.frequency_hz - truth.frequency_hz;
      sf += ef;
      sf2 += ef * ef;
      sstd += fit.frequency_std_hz;
      if (std::abs(ef) > half_bin_hz) ++row.outliers;
      for (int a = 0; a < kAxes; ++a) {
        if (!sc.active[a]) continue;
        const double ea = fit.axis[a].amplitude - amp_true[a];
        sa += ea;
        sa2 += ea * ea;
        ++n_amp;
      }
    } else {
      ++row.invalid;
    }
    double f_fft = 0.0;
    std::array<double, kAxes> a_fft{};
    fft_peak.estimate(frame.samples, frame.sample_rate_hz, sc.active, f_fft, a_fft);
    ff2 += (f_fft - truth.frequency_hz) * (f_fft - truth.frequency_hz);
    for (int a = 0; a < kAxes; ++a) {
      if (!sc.active[a]) continue;
      fa2 += (a_fft[a] - amp_true[a]) * (a_fft[a] - amp_true[a]);
      ++n_fft_amp;
    }
  }
  const double nv = n_valid > 0 ? static_cast<double>(n_valid) : core::kNaN;
  row.rmse_f = std::sqrt(sf2 / nv);
  row.bias_f = sf / nv;
  row.mean_std_f = sstd / nv;
  row.rmse_a = std::sqrt(sa2 / static_cast<double>(n_amp));
  row.bias_a = sa / static_cast<double>(n_amp);
  row.fft_rmse_f = std::sqrt(ff2 / static_cast<double>(draws));
  row.fft_rmse_a = std::sqrt(fa2 / static_cast<double>(n_fft_amp));
  return row;
}

void print_plain(const std::vector<Row>& rows, int draws) {
  std::printf(
      "Sine-fit efficiency: f = %.2f Hz, fs = %.0f Hz, N = %td, sigma = %.1f, %d draws per row\n"
      "SNR = A^2/(2 sigma^2), A = semi-major axis; ratios are RMSE / sqrt(CRLB) "
      "(standard error of a ratio ~ %.1f %%)\n\n",
      kFrequencyHz, kSampleRateHz, static_cast<std::ptrdiff_t>(kSamples), kNoiseStd, draws,
      100.0 / std::sqrt(2.0 * draws));
  std::printf("%-12s %6s | %10s %10s %7s %8s %9s | %9s %9s %7s %8s | %9s %9s | %4s %4s %s\n",
              "case", "SNR", "sqrtCRLB_f", "RMSE_f", "ratio_f", "bias/crb", "stdf/RMSE",
              "sqrtCRB_A", "RMSE_A", "ratio_A", "bias/crb", "FFT r_f", "FFT r_A", "outl", "inv",
              "goal");
  for (const Row& r : rows) {
    std::printf(
        "%-12s %6.1f | %10.3e %10.3e %7.3f %8.3f %9.3f | %9.3e %9.3e %7.3f %8.3f | %9.1f %9.1f |"
        " %4d %4d %s\n",
        r.scenario, r.snr_db, r.crlb_f, r.rmse_f, r.ratio_f(), r.bias_f / r.crlb_f,
        r.mean_std_f / r.rmse_f, r.crlb_a, r.rmse_a, r.ratio_a(), r.bias_a / r.crlb_a,
        r.fft_rmse_f / r.crlb_f, r.fft_rmse_a / r.crlb_a, r.outliers, r.invalid,
        r.goal_applies() ? (r.goal_met() ? "met" : "MISSED") : "-");
  }
}

void print_markdown(const std::vector<Row>& rows) {
  std::printf(
      "| case | SNR (dB) | √CRLB f (Hz) | RMSE f (Hz) | ratio f | σ̂_f / RMSE | √CRLB A | RMSE A |"
      " ratio A | FFT-peak ratio f | FFT-peak ratio A | outliers | goal |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (const Row& r : rows) {
    std::printf(
        "| %s | %.0f | %.3e | %.3e | %.3f | %.3f | %.3e | %.3e | %.3f | %.0f | %.0f | %d | %s |\n",
        r.scenario, r.snr_db, r.crlb_f, r.rmse_f, r.ratio_f(), r.mean_std_f / r.rmse_f, r.crlb_a,
        r.rmse_a, r.ratio_a(), r.fft_rmse_f / r.crlb_f, r.fft_rmse_a / r.crlb_a, r.outliers,
        r.goal_applies() ? (r.goal_met() ? "met" : "**missed**") : "–");
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool markdown = false;
  int draws = 4000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) {
      markdown = true;
    } else if (std::strcmp(argv[i], "--draws") == 0 && i + 1 < argc) {
      draws = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--markdown] [--draws N]\n", argv[0]);
      return 2;
    }
  }
  if (draws < 2) {
    std::fprintf(stderr, "--draws must be at least 2\n");
    return 2;
  }

  std::vector<Row> rows;
  for (std::size_t s = 0; s < kScenarios.size(); ++s) {
    for (std::size_t i = 0; i <= 10; ++i) {
      const double snr_db = -10.0 + 5.0 * static_cast<double>(i);
      rows.push_back(run(kScenarios[s], s, i, snr_db, draws));
    }
  }
  if (markdown) {
    print_markdown(rows);
  } else {
    print_plain(rows, draws);
  }

  int missed = 0;
  for (const Row& r : rows) missed += (r.goal_applies() && !r.goal_met()) ? 1 : 0;
  std::printf(
      "\nGoal RMSE/sqrt(CRLB) <= %.2f (frequency and amplitude) for SNR >= %.0f dB: %s\n",
      kGoalRatio, kGoalFromSnrDb,
      missed == 0 ? "met at every SNR" : (std::to_string(missed) + " row(s) missed").c_str());
  return 0;
}
