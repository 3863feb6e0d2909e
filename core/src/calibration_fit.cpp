#include "orbitmon/core/calibration_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlopt.hpp>
#include <numbers>

namespace orbitmon::core {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kMg = kStandardGravity * 1e-3;  // m/s² per mg

template <typename... Args>
std::string say(const char* fmt, Args... args) {
  char buf[320];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// For a trial rotation, per axis i the least-squares line ref_i ≈ g_i u_i + c_i over positions.
struct GainOffset {
  Eigen::Vector3d gain;
  Eigen::Vector3d offset;
  double cost2 = 0.0;
};

GainOffset solve_gain_offset(const Eigen::Matrix3Xd& u, const Eigen::Matrix3Xd& ref) {
  GainOffset r;
  const double k = static_cast<double>(u.cols());
  for (int i = 0; i < kAxes; ++i) {
    const double su = u.row(i).sum(), sy = ref.row(i).sum();
    const double suu = u.row(i).squaredNorm(), suy = u.row(i).dot(ref.row(i));
    const double det = k * suu - su * su;
    r.gain[i] = det != 0.0 ? (k * suy - su * sy) / det : kNaN;
    r.offset[i] = (sy - r.gain[i] * su) / k;
    r.cost2 += (ref.row(i).array() - r.gain[i] * u.row(i).array() - r.offset[i]).square().sum();
  }
  return r;
}

// NLopt's objective: ‖M_r − M_c‖_F for trial angles, the linear part solved inside (eq. 6).
struct AngleObjective {
  const Eigen::Matrix3Xd* measured;
  const Eigen::Matrix3Xd* reference;
  int evaluations;
  static double cost(const std::vector<double>& phi, std::vector<double>&, void* self) {
    auto* o = static_cast<AngleObjective*>(self);
    ++o->evaluations;
    const Eigen::Matrix3Xd u =
        chip_rotation(Eigen::Vector3d(phi[0], phi[1], phi[2])) * *o->measured;
    return std::sqrt(solve_gain_offset(u, *o->reference).cost2);
  }
};

using Model =
    std::function<Eigen::Vector3d(const Eigen::VectorXd& theta, const Eigen::Vector3d& m)>;

// Linearised parameter covariance from the position noise: with residuals r(θ, m) and
// H = J_θᵀJ_θ, δθ = −H⁻¹J_θᵀ J_m δm, so Cov θ = H⁻¹ J_θᵀ (J_m Σ_m J_mᵀ) J_θ H⁻¹.
Eigen::MatrixXd parameter_covariance(const Model& model, const Eigen::VectorXd& theta,
                                     const std::vector<GravityCapture>& pos) {
  const auto k = static_cast<Eigen::Index>(pos.size());
  const Eigen::Index p = theta.size();
  Eigen::MatrixXd j_theta(3 * k, p);
  Eigen::MatrixXd sigma_r = Eigen::MatrixXd::Zero(3 * k, 3 * k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Vector3d m = pos[static_cast<std::size_t>(i)].mean;
    for (Eigen::Index q = 0; q < p; ++q) {
      const double h = 1e-6 * std::max(1.0, std::abs(theta[q]));
      Eigen::VectorXd tp = theta, tm = theta;
      tp[q] += h;
      tm[q] -= h;
      j_theta.block(3 * i, q, 3, 1) = -(model(tp, m) - model(tm, m)) / (2 * h);
    }
    Eigen::Matrix3d j_m;
    for (int a = 0; a < kAxes; ++a) {
      const double h = 1e-6 * std::max(1.0, std::abs(m[a]));
      Eigen::Vector3d mp = m, mm = m;
      mp[a] += h;
      mm[a] -= h;
      j_m.col(a) = -(model(theta, mp) - model(theta, mm)) / (2 * h);
    }
    const GravityCapture& c = pos[static_cast<std::size_t>(i)];
    const Eigen::Matrix3d sigma_m =
        c.noise_std.array().square().matrix().asDiagonal() * (1.0 / c.samples);
    sigma_r.block(3 * i, 3 * i, 3, 3) = j_m * sigma_m * j_m.transpose();
  }
  const Eigen::MatrixXd h_inv = (j_theta.transpose() * j_theta).inverse();
  return h_inv * j_theta.transpose() * sigma_r * j_theta * h_inv;
}

std::string check_inputs(const std::vector<GravityCapture>& pos, const Eigen::Matrix3Xd& ref,
                         const CalibrationFitConfig& c) {
  const auto k = pos.size();
  if (k != static_cast<std::size_t>(ref.cols())) {
    return say("%zu positions were given but the reference matrix has %ld columns", k,
               static_cast<long>(ref.cols()));
  }
  if (k < 6) return say("%zu positions were given; at least six are needed", k);
  if (!ref.allFinite()) return "the reference matrix contains a value that is not a number";
  // The reference must span all three axes affinely, or some gain/offset is undetermined.
  Eigen::MatrixXd x(4, static_cast<Eigen::Index>(k));
  x.topRows(3) = ref;
  x.row(3).setOnes();
  if (Eigen::FullPivLU<Eigen::MatrixXd>(x).rank() < 4) {
    return "the reference directions do not cover all three axes in both senses (a face or axis "
           "is missing)";
  }
  for (std::size_t i = 0; i < k; ++i) {
    const GravityCapture& p = pos[i];
    const double ref_g = ref.col(static_cast<Eigen::Index>(i)).norm();
    if (!p.mean.allFinite() || !p.noise_std.allFinite()) {
      return say("position %zu has no usable data (empty, or NaN values)", i + 1);
    }
    if (p.samples < c.min_samples) {
      return say("position %zu has %.0f samples; at least %.0f are needed", i + 1, p.samples,
                 c.min_samples);
    }
    if (p.noise_std.maxCoeff() > c.still_max_std_m_s2) {
      return say("position %zu was not still: an axis spread of %.3f m/s² exceeds %.3f m/s²", i + 1,
                 p.noise_std.maxCoeff(), c.still_max_std_m_s2);
    }
    if (std::abs(p.mean.norm() - ref_g) > 0.15 * ref_g) {
      return say("position %zu reads %.2f m/s², not gravity (%.2f m/s²): is it a static capture?",
                 i + 1, p.mean.norm(), ref_g);
    }
  }
  const double min_sep = c.min_direction_separation_deg;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) {
      auto angle = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * kDeg;
      };
      const double measured = angle(pos[i].mean, pos[j].mean);
      const double expected =
          angle(ref.col(static_cast<Eigen::Index>(i)), ref.col(static_cast<Eigen::Index>(j)));
      if (measured < min_sep && expected >= min_sep) {
        return say(
            "positions %zu and %zu read the same direction (%.1f° apart) but should be "
            "%.0f° apart: the module was not turned between them",
            i + 1, j + 1, measured, expected);
      }
    }
  }
  return {};
}

}  // namespace

Eigen::Matrix3Xd paper_reference(double g) {
  Eigen::Matrix3Xd m(3, 6);
  m << 0, -g, 0, 0, g, 0,  //
      g, 0, 0, -g, 0, 0,   //
      0, 0, g, 0, 0, -g;
  return m;
}

CalibrationFit fit_calibration(const std::vector<GravityCapture>& positions,
                               const Eigen::Matrix3Xd& reference,
                               const CalibrationFitConfig& config) {
  CalibrationFit fit;
  fit.model = config.model;
  fit.reason = check_inputs(positions, reference, config);
  if (!fit.reason.empty()) return fit;

  const auto k = static_cast<Eigen::Index>(positions.size());
  Eigen::Matrix3Xd m(3, k);
  for (Eigen::Index i = 0; i < k; ++i) m.col(i) = positions[static_cast<std::size_t>(i)].mean;

  Model model;
  Eigen::VectorXd theta;
  if (config.model == CalibrationModelKind::rotation9) {
    // Variable projection: only the angles are searched; G and c follow by least squares.
    AngleObjective objective{&m, &reference, 0};
    nlopt::opt opt(nlopt::LN_NELDERMEAD, 3);
    opt.set_min_objective(&AngleObjective::cost, &objective);
    opt.set_initial_step(std::vector<double>(3, 0.05));  // ≈ 3°, the scale of chip misalignment
    opt.set_xtol_abs(1e-11);
    opt.set_ftol_abs(1e-14);
    opt.set_maxeval(20000);
    std::vector<double> phi(3, 0.0);  // the paper's start: all angles 0 (§9.1)
    double best = 0.0;
    try {
      opt.optimize(phi, best);
    } catch (const std::exception& e) {
      fit.reason = say("the calibration optimiser failed: %s", e.what());
      return fit;
    }
    fit.evaluations = objective.evaluations;
    const Eigen::Vector3d angles(phi[0], phi[1], phi[2]);
    const GainOffset lin = solve_gain_offset(chip_rotation(angles) * m, reference);
    fit.params.gain = lin.gain;
    fit.params.offset = lin.offset;
    fit.params.angle_rad = angles;
    fit.map = to_affine(fit.params);
    theta.resize(9);
    theta << angles, lin.gain, lin.offset;
    model = [](const Eigen::VectorXd& t, const Eigen::Vector3d& v) -> Eigen::Vector3d {
      return t.segment<3>(3).asDiagonal() * (chip_rotation(t.head<3>()) * v) + t.tail<3>();
    };
  } else {
    // [A c] = M_r Xᵀ (X Xᵀ)⁻¹ with X = [M; 1ᵀ]: plain linear least squares.
    Eigen::MatrixXd x(4, k);
    x.topRows(3) = m;
    x.row(3).setOnes();
    const Eigen::MatrixXd ac =
        (x * x.transpose()).ldlt().solve(x * reference.transpose()).transpose();
    fit.map.matrix = ac.leftCols(3);
    fit.map.offset = ac.col(3);
    fit.params.gain = fit.map.matrix.rowwise().norm();
    fit.params.offset = fit.map.offset;
    fit.evaluations = 1;
    theta.resize(12);
    for (int r = 0; r < 3; ++r) theta.segment<3>(3 * r) = fit.map.matrix.row(r).transpose();
    theta.tail<3>() = fit.map.offset;
    model = [](const Eigen::VectorXd& t, const Eigen::Vector3d& v) -> Eigen::Vector3d {
      Eigen::Matrix3d a;
      a << t.segment<3>(0).transpose(), t.segment<3>(3).transpose(), t.segment<3>(6).transpose();
      return a * v + t.tail<3>();
    };
  }

  // Residuals per position and the Frobenius cost (6).
  double cost2 = 0.0;
  fit.residual_m_s2.resize(static_cast<std::size_t>(k));
  for (Eigen::Index i = 0; i < k; ++i) {
    const double r = (reference.col(i) - apply_calibration(fit.map, m.col(i))).norm();
    fit.residual_m_s2[static_cast<std::size_t>(i)] = r;
    cost2 += r * r;
  }
  fit.cost_frobenius = std::sqrt(cost2);

  // Table 2 units and uncertainties.
  const Eigen::MatrixXd cov = parameter_covariance(model, theta, positions);
  fit.offset_mg = fit.map.offset / kMg;
  fit.offset_mg_std = cov.diagonal().tail<3>().cwiseSqrt() / kMg;
  if (config.model == CalibrationModelKind::rotation9) {
    fit.gain = fit.params.gain;
    fit.angle_deg = fit.params.angle_rad * kDeg;
    fit.angle_deg_std = cov.diagonal().head<3>().cwiseSqrt() * kDeg;
    fit.gain_std = cov.diagonal().segment<3>(3).cwiseSqrt();
  } else {
    fit.gain = fit.params.gain;
    // Row norm of A: first-order σ from the row's covariance block.
    for (int r = 0; r < 3; ++r) {
      const Eigen::Vector3d row = fit.map.matrix.row(r).transpose();
      const Eigen::Vector3d grad = row / row.norm();
      fit.gain_std[r] = std::sqrt(grad.dot(cov.block<3, 3>(3 * r, 3 * r) * grad));
    }
  }

  // Acceptance.
  for (Eigen::Index i = 0; i < k; ++i) {
    const double r = fit.residual_m_s2[static_cast<std::size_t>(i)];
    if (r > config.max_residual_m_s2) {
      fit.reason =
          say("position %ld does not fit the model (residual %.3f m/s² > %.3f m/s²): wrong "
              "face down, or the module moved",
              static_cast<long>(i + 1), r, config.max_residual_m_s2);
      return fit;
    }
  }
  const char* axis = "xyz";
  for (int a = 0; a < kAxes; ++a) {
    if (!(std::abs(fit.gain[a] - 1.0) <= config.max_gain_deviation)) {
      fit.reason = say("gain %c = %.4f deviates from 1 by more than %.3f", axis[a], fit.gain[a],
                       config.max_gain_deviation);
      return fit;
    }
    if (!(std::abs(fit.offset_mg[a]) <= config.max_offset_mg[a])) {
      fit.reason = say("offset %c = %.1f mg exceeds the datasheet zero-g tolerance of ±%.0f mg",
                       axis[a], fit.offset_mg[a], config.max_offset_mg[a]);
      return fit;
    }
  }
  fit.accepted = true;
  return fit;
}

}  // namespace orbitmon::core
