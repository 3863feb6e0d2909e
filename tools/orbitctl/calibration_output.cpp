#include "calibration_output.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace orbitctl {

namespace {

using json = nlohmann::ordered_json;
using orbitmon::core::CalibrationModelKind;

json number(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

json vector3(const Eigen::Vector3d& v) {
  return json::array({number(v[0]), number(v[1]), number(v[2])});
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string pad(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : std::string(width - text.size(), ' ') + text;
}

// "value ± sigma" per axis, right-aligned in columns.
void value_row(std::ostream& out, const char* label, const Eigen::Vector3d& value,
               const Eigen::Vector3d& sigma, int decimals) {
  char head[32];
  std::snprintf(head, sizeof head, "  %-20s", label);
  out << head;
  for (int i = 0; i < 3; ++i) {
    const std::string cell = std::isfinite(value[i])
                                 ? fixed(value[i], decimals) + " ± " + fixed(sigma[i], decimals)
                                 : "n/a";
    out << pad(cell, 22);
  }
  out << '\n';
}

void plain_row(std::ostream& out, const char* label, const Eigen::Vector3d& value, int decimals) {
  char head[32];
  std::snprintf(head, sizeof head, "  %-20s", label);
  out << head;
  for (int i = 0; i < 3; ++i) out << pad(fixed(value[i], decimals), 22);
  out << '\n';
}

}  // namespace

const char* model_name(CalibrationModelKind model) {
  return model == CalibrationModelKind::rotation9 ? "rotation9" : "affine12";
}

json calibration_to_json(const CalibrationReport& r) {
  const auto& fit = r.fit;
  json j;
  j["accepted"] = fit.accepted;
  j["reason"] = fit.accepted ? json(nullptr) : json(r.reason);
  j["model"] = model_name(fit.model);
  j["gain"] = vector3(fit.gain);
  j["gain_std"] = vector3(fit.gain_std);
  j["offset_mg"] = vector3(fit.offset_mg);
  j["offset_mg_std"] = vector3(fit.offset_mg_std);
  j["angle_deg"] = vector3(fit.angle_deg);  // null for affine12: it has no angles
  j["angle_deg_std"] = vector3(fit.angle_deg_std);
  json matrix = json::array();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) matrix.push_back(number(fit.map.matrix(row, col)));
  }
  j["matrix"] = matrix;
  j["offset_m_s2"] = vector3(fit.map.offset);
  json residual = json::array();
  for (double v : fit.residual_m_s2) residual.push_back(number(v));
  j["residual"] = residual;
  j["cost_frobenius"] = number(fit.cost_frobenius);
  j["positions"] = r.positions;
  json reference = json::array();
  for (int axis = 0; axis < 3; ++axis) {
    json row = json::array();
    for (Eigen::Index k = 0; k < r.reference_m_s2.cols(); ++k) {
      row.push_back(number(r.reference_m_s2(axis, k)));
    }
    reference.push_back(row);
  }
  j["reference_m_s2"] = reference;
  j["g_local_m_s2"] = number(r.g_local_m_s2);
  return j;
}

void write_calibration_table(std::ostream& out, const CalibrationReport& r) {
  const auto& fit = r.fit;
  const bool rotation = fit.model == CalibrationModelKind::rotation9;
  out << "calibration  model " << model_name(fit.model)
      << (rotation ? " (m_c = G R_m m + c, eq. 1)" : " (m_c = A m + c)") << "  "
      << r.positions.size() << " positions  g_L " << fixed(r.g_local_m_s2, 5) << " m/s²\n";
  out << "  " << std::string(20, ' ') << pad("x", 22) << pad("y", 22) << pad("z", 22) << '\n';
  value_row(out, rotation ? "gain" : "gain (row norm of A)", fit.gain, fit.gain_std, 6);
  value_row(out, "offset (mg)", fit.offset_mg, fit.offset_mg_std, 3);
  value_row(out, "angle (deg)", fit.angle_deg, fit.angle_deg_std, 4);
  for (int row = 0; row < 3; ++row) {
    const char* label = row == 0 ? (rotation ? "matrix A = G R_m" : "matrix A") : "";
    plain_row(out, label, fit.map.matrix.row(row).transpose(), 6);
  }
  plain_row(out, "offset c (m/s²)", fit.map.offset, 6);

  out << "  position  reference (m/s²)               residual (m/s²)  file\n";
  for (std::size_t k = 0; k < r.positions.size(); ++k) {
    const Eigen::Vector3d ref = r.reference_m_s2.col(static_cast<Eigen::Index>(k));
    char line[96];
    std::snprintf(line, sizeof line, "  %8zu  (%8.4f, %8.4f, %8.4f)", k + 1, ref[0], ref[1],
                  ref[2]);
    const double residual =
        k < fit.residual_m_s2.size() ? fit.residual_m_s2[k] : orbitmon::core::kNaN;
    out << line << pad(fixed(residual, 6), 17) << "  " << r.positions[k] << '\n';
  }
  out << "  cost ||M_r - M_c||_F (eq. 6)  " << fixed(fit.cost_frobenius, 6) << " m/s²\n";
  if (fit.accepted) {
    out << "ACCEPTED\n";
  } else {
    out << "REFUSED: " << r.reason << '\n';
  }
}

}  // namespace orbitctl
